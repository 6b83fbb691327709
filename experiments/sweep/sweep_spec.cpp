#include "mast/experiments/sweep/sweep_spec.hpp"

#include <cmath>
#include <random>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/config/config_table.hpp"
#include "mast/experiments/results/output_directory.hpp"

namespace mast::experiments {
namespace fs = std::filesystem;
namespace {

std::string read_text(const fs::path& file, const std::string& what) {
  auto text = read_file(file);
  if (!text) throw InputError(file.string() + ": cannot open " + what);
  return std::move(*text);
}

nlohmann::json rounded(double v, bool integer) {
  if (integer) return static_cast<long long>(std::llround(v));
  return v;
}

SweepParameter read_parameter(const ConfigTable& t, const std::string& mode) {
  SweepParameter p;
  p.key = t.string("key");
  p.integer = t.boolean_or("integer", false);
  const std::string scale = t.choice_or("scale", "linear", {"linear", "log"});
  p.log = scale == "log";
  const Range positive_if_log = p.log ? Range::positive() : Range::any();
  if (mode == "random") {
    p.min = t.number("min", positive_if_log);
    p.max = t.number("max", positive_if_log);
    if (!(p.max > p.min)) t.fail("max", "must be greater than min");
    return p;
  }
  const int ways = t.has("values") + t.has("from") + t.has("choices");
  if (ways != 1) t.fail("key", "needs exactly one of values, from/to/count or choices");
  if (t.has("values")) {
    for (double v : t.numbers("values", Range::any(), 1, 100000)) p.values.push_back(rounded(v, p.integer));
  } else if (t.has("choices")) {
    for (const auto& s : t.strings("choices", 1)) p.values.push_back(s);
  } else {
    const double from = t.number("from", positive_if_log), to = t.number("to", positive_if_log);
    const long count = static_cast<long>(t.integer("count", Range::between(1, 100000)));
    for (long k = 0; k < count; ++k) {
      const double u = count == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(count - 1);
      const double v = p.log ? from * std::pow(to / from, u) : from + (to - from) * u;
      p.values.push_back(rounded(v, p.integer));
    }
  }
  return p;
}

}  // namespace

bool is_sweep_file(const fs::path& file) {
  return file.extension() == ".toml" && file.stem().string().find("sweep") != std::string::npos;
}

SweepSpec load_sweep(const fs::path& file) {
  SweepSpec s;
  s.file = file;
  s.text = read_text(file, "sweep file");
  const ConfigTable root = ConfigTable::parse(s.text, file.string());
  const ConfigTable sw = root.table("sweep");
  s.base = file.parent_path() / sw.string("base");
  s.description = sw.string_or("description", "sweep of " + s.base.filename().string());
  s.mode = sw.choice_or("mode", "grid", {"grid", "zip", "random"});
  if (s.mode == "random") {
    s.random_points = static_cast<long>(sw.integer("points", Range::between(1, 1000000)));
    s.seed = static_cast<std::uint64_t>(sw.integer_or("seed", 1, Range::non_negative()));
  }
  s.outputs = sw.strings("outputs");
  for (const auto& t : root.tables("parameter")) s.parameters.push_back(read_parameter(t, s.mode));
  if (s.parameters.empty()) root.fail("parameter", "needs at least one [[parameter]]");
  if (s.mode == "zip")
    for (const auto& p : s.parameters)
      if (p.values.size() != s.parameters.front().values.size())
        root.fail("parameter", "mode \"zip\" needs the same number of values for every parameter ('" + p.key +
                                   "' has " + std::to_string(p.values.size()) + ", '" + s.parameters.front().key +
                                   "' " + std::to_string(s.parameters.front().values.size()) + ")");
  if (s.mode == "grid") {
    double n = 1;
    for (const auto& p : s.parameters) n *= static_cast<double>(p.values.size());
    if (n > 1e6) root.fail("parameter", "makes " + std::to_string(static_cast<long long>(n)) + " points, more than 1,000,000");
  }
  root.finish();
  s.base_text = read_text(s.base, "base config (sweep.base of " + file.string() + ")");
  return s;
}

std::vector<SweepPoint> SweepSpec::points() const {
  std::vector<SweepPoint> out;
  if (mode == "random") {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (long k = 0; k < random_points; ++k) {
      SweepPoint p;
      for (const auto& q : parameters) {
        const double u = unit(rng);
        const double v = q.log ? q.min * std::pow(q.max / q.min, u) : q.min + (q.max - q.min) * u;
        p.emplace_back(q.key, rounded(v, q.integer));
      }
      out.push_back(std::move(p));
    }
  } else if (mode == "zip") {
    for (std::size_t k = 0; k < parameters.front().values.size(); ++k) {
      SweepPoint p;
      for (const auto& q : parameters) p.emplace_back(q.key, q.values[k]);
      out.push_back(std::move(p));
    }
  } else {
    std::vector<std::size_t> at(parameters.size(), 0);
    while (true) {
      SweepPoint p;
      for (std::size_t q = 0; q < parameters.size(); ++q) p.emplace_back(parameters[q].key, parameters[q].values[at[q]]);
      out.push_back(std::move(p));
      std::size_t q = parameters.size();  // odometer: the last parameter varies fastest
      while (q > 0 && ++at[q - 1] == parameters[q - 1].values.size()) at[--q] = 0;
      if (q == 0) break;
    }
  }
  return out;
}

}  // namespace mast::experiments
