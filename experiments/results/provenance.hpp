#pragma once
// Where a result came from: enough to reproduce it (version, revision, config hash, seed,
// library versions) and to tell two runs apart.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace mast::experiments {

const char* mast_version();
const char* git_revision();  // generated at build time (cmake/write_revision.cmake)

/// {"mast_version", "git_revision", "config_sha256", "seed", "started_utc", "libraries": {...}}
nlohmann::json provenance(const std::string& config_text, std::uint64_t seed);

}  // namespace mast::experiments
