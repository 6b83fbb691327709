#pragma once
// The splitmix64 finaliser (Steele, Lea and Flood): a fixed 64-bit mix, the same on every
// machine, for seeded rules that must not depend on the order things are processed in.
#include <cstdint>

namespace mast::common {

inline std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace mast::common
