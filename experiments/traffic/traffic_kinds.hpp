#pragma once
// The experiment kinds of thesis chapters 7-8 (lane-less traffic):
//   traffic_lane_less   cases S1 (congested, fixed graph) and S3 (sparse, overtaking):
//                       cones, layers, the X/Y models, switching times, Theorems 8-10 at the
//                       end state and a Theorem 12 dwell-time certificate
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind traffic_lane_less_kind();

}  // namespace mast::experiments
