#pragma once
// The footprint-overlap record of a lane-less run (footprint_overlaps.hpp) as summary keys, one
// shape for every command and experiment that reports it.
#include <nlohmann/json.hpp>

#include "mast/dynamics/traffic/footprint_overlaps.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments::traffic {

/// [a, b] for a pair of vehicle ids, null when there is none (a < 0).
inline nlohmann::json id_pair(int a, int b) {
  return a < 0 ? nlohmann::json(nullptr) : nlohmann::json::array({a, b});
}

inline nlohmann::json overlap_json(const dynamics::traffic::OverlapRecord& ov) {
  return {{"overlap_instants_checked", ov.instants},
          {"overlap_events", ov.events},
          {"first_overlap_t_s", number_or_null(ov.first_t)},
          {"first_overlap_pair", id_pair(ov.first_a, ov.first_b)},
          {"max_penetration_depth_m", ov.max_depth},
          {"max_penetration_t_s", number_or_null(ov.max_depth_t)},
          {"max_penetration_pair", id_pair(ov.max_depth_a, ov.max_depth_b)},
          {"min_separation_m", number_or_null(ov.min_separation)},
          {"min_separation_t_s", number_or_null(ov.min_separation_t)},
          {"min_separation_pair", id_pair(ov.min_separation_a, ov.min_separation_b)}};
}

}  // namespace mast::experiments::traffic
