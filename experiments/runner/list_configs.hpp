#pragma once
// The shipped experiment configs, found under experiments/ with their one-line descriptions.
#include <filesystem>
#include <string>
#include <vector>

#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

struct ShippedConfig {
  std::filesystem::path file;  // relative to the experiments folder's parent
  std::string kind;  // the experiment kind, "sweep", or "invalid"
  std::string description;
};

/// Every *.toml under `dir`, sorted by path; configs that fail to load are listed with the error.
/// Sweep files (*sweep*.toml) are listed with kind "sweep".
std::vector<ShippedConfig> shipped_configs(const ExperimentKinds& kinds, const std::filesystem::path& dir);

}  // namespace mast::experiments
