#pragma once
// Seeded rules on vehicle ids that do not depend on the order vehicles are processed in (the
// batch identification runs them on any number of threads and ranks): a per-vehicle seed for
// multi-start fits, and the split of a recording into fitting and held-out validation
// vehicles.
#include <cstdint>

#include "mast/common/splitmix.hpp"

namespace mast::fitting {

/// The splitmix64 finaliser (Steele, Lea and Flood) of seed and id: fixed 64-bit integer
/// arithmetic, so the same on every machine.
inline std::uint64_t vehicle_seed(std::uint64_t seed, int id) {
  return common::splitmix64(seed ^ (static_cast<std::uint64_t>(static_cast<std::uint32_t>(id)) * 0x9E3779B97F4A7C15ULL));
}

/// Is vehicle `id` held out for validation? A uniform u in [0, 1) from vehicle_seed(seed, id)
/// (its top 53 bits) below `fraction`: about that share of the vehicles, the same ones for a
/// seed whatever else the recording holds.
inline bool held_out(int id, std::uint64_t seed, double fraction) {
  const double u = static_cast<double>(vehicle_seed(seed, id) >> 11) * 0x1.0p-53;
  return u < fraction;
}

}  // namespace mast::fitting
