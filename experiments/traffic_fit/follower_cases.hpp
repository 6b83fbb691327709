#pragma once
// The modelled vehicles of an identification case as IDM followers (the longitudinal
// baseline of thesis 8.4): the leader of a follower at each step is the vehicle with the
// largest Y weight in the observed graph (none: free road, NaN leader), its position observed
// (modelled) or replayed, shifted so that the gap uses one leader length per follower.
#include <vector>

#include "mast/problems/traffic/idm_calibration.hpp"
#include "mast/problems/traffic/lane_less_identification.hpp"

namespace mast::experiments::traffic_fit {

/// One follower per modelled vehicle of `c`, named "<case> vehicle <data id>"; `data_id` maps
/// case ids to data ids.
std::vector<problems::FollowerCase> follower_cases(const problems::IdentificationCase& c,
                                                   const std::vector<int>& data_id);

}  // namespace mast::experiments::traffic_fit
