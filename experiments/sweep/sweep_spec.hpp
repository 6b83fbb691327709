#pragma once
// A sweep file: a base experiment config and the parameters to vary.
//   [sweep]
//   base = "exchange_rate_study.toml"      # relative to the sweep file
//   description = "..."
//   mode = "grid"                          # grid: every combination (first parameter slowest)
//                                          # zip: the i-th value of every parameter together
//                                          # random: `points` draws, seeded by `seed`
//   points = 200                           # random only
//   seed = 1                               # random only
//   outputs = ["critical_rate_hz"]         # summary.json outputs gathered (dotted for nested)
//   [[parameter]]
//   key = "network.damping_per_s"          # dotted key of the base config ([i] for arrays)
//   values = [0.5, 1.0]                    # or from, to, count (and scale = "log"): a grid;
//                                          # or choices = ["a", "b"] (strings); random: min, max
//   integer = false                        # round every value to an integer
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace mast::experiments {

struct SweepParameter {
  std::string key;
  std::vector<nlohmann::json> values;  // grid and zip
  double min = 0, max = 0;             // random
  bool log = false, integer = false;
};

using SweepPoint = std::vector<std::pair<std::string, nlohmann::json>>;

struct SweepSpec {
  std::filesystem::path file, base;
  std::string text, base_text, description, mode = "grid";
  std::vector<SweepParameter> parameters;
  long random_points = 0;
  std::uint64_t seed = 1;
  std::vector<std::string> outputs;

  /// The points in their fixed order; the same on every run, thread and rank.
  std::vector<SweepPoint> points() const;
};

/// Reads and checks a sweep file (strict, as experiment configs); throws InputError naming the
/// file, line and key. The base config is read but validated only when a point is built.
SweepSpec load_sweep(const std::filesystem::path& file);

/// Is this file a sweep file (named *sweep*.toml)? `mast list` and the suite run them as sweeps.
bool is_sweep_file(const std::filesystem::path& file);

}  // namespace mast::experiments
