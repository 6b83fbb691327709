#pragma once
// SHA-256 (FIPS 180-4), for config hashes in provenance. Small and dependency-free.
#include <string>
#include <string_view>

namespace mast::experiments {

/// Lower-case hex digest of `data`.
std::string sha256_hex(std::string_view data);

}  // namespace mast::experiments
