#pragma once
// The IDM baseline's estimate as the traffic_fit kinds record it, one shape for the single
// window (summary.json outputs.idm) and the batch (each vehicle's record): status, success,
// values, stderr and flags by parameter (units in the names), and the evaluations.
#include <nlohmann/json.hpp>

#include "mast/fitting/traffic/idm_fit.hpp"

namespace mast::experiments::traffic_fit {

/// The IDM parameters v0, T, s0, a, b as the records and tables name them.
inline constexpr const char* kIdmKeysWithUnits[problems::kIdmParameters] = {"v0_mps", "T_s", "s0_m", "a_mps2", "b_mps2"};

nlohmann::json idm_record(const fitting::IdmEstimate& idm);

}  // namespace mast::experiments::traffic_fit
