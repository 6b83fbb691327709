#include "mast/experiments/results/provenance.hpp"

#include <chrono>
#include <ctime>

#include "mast/experiments/results/sha256.hpp"
#include "mast/solvers/library_versions.hpp"
#include "mast/version.hpp"

namespace mast::experiments {

const char* mast_version() { return MAST_VERSION_STRING; }

nlohmann::json provenance(const std::string& config_text, std::uint64_t seed) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[32];
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &utc);
  nlohmann::json libs;
  for (const auto& [name, version] : solvers::library_versions()) libs[name] = version;
  return {{"mast_version", mast_version()},
          {"git_revision", git_revision()},
          {"config_sha256", sha256_hex(config_text)},
          {"seed", seed},
          {"started_utc", stamp},
          {"libraries", libs}};
}

}  // namespace mast::experiments
