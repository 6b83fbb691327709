#include "mast/experiments/runner/list_configs.hpp"

#include <algorithm>

#include "mast/experiments/runner/run_config.hpp"
#include "mast/experiments/sweep/sweep_spec.hpp"

namespace mast::experiments {
namespace fs = std::filesystem;

std::vector<ShippedConfig> shipped_configs(const ExperimentKinds& kinds, const fs::path& dir) {
  std::vector<ShippedConfig> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".toml") continue;
    ShippedConfig c;
    c.file = fs::relative(entry.path(), dir.parent_path());
    try {
      if (is_sweep_file(entry.path())) {  // a sweep over another config (mast sweep)
        const SweepSpec spec = load_sweep(entry.path());
        c.kind = "sweep";
        c.description = spec.description;
      } else {
        LoadedConfig loaded = load_config(kinds, entry.path());
        c.kind = loaded.kind->name;
        c.description = loaded.description;
      }
    } catch (const std::exception& e) {
      c.kind = "invalid";
      c.description = e.what();
    }
    out.push_back(std::move(c));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.file < b.file; });
  return out;
}

}  // namespace mast::experiments
