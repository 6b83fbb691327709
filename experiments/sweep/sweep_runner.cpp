#include "mast/experiments/sweep/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <sstream>
#include <unistd.h>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/progress.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/runner/run_config.hpp"
#include "mast/experiments/sweep/shared_work.hpp"
#include "mast/experiments/sweep/toml_override.hpp"
#include "mast/common/csv_table.hpp"

namespace mast::experiments {
namespace fs = std::filesystem;
using nlohmann::json;

std::string point_name(long index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "p%06ld", index);
  return buf;
}

namespace {

struct PointPaths {
  fs::path ok, failed, error;
  bool done() const {
    return fs::exists(ok / "summary.json") || fs::exists(failed / "summary.json") || fs::exists(error);
  }
};

PointPaths paths_of(const fs::path& out, long i) {
  const fs::path d = out / "points";
  const std::string n = point_name(i);
  return {d / n, d / (n + ".failed"), d / (n + ".error.json")};
}

// What the config of a point stands for: a file beside the base, so that paths inside the base
// (data files) resolve as they do for the base itself. The text is kept in the point's folder.
fs::path point_config_file(const SweepSpec& spec, long i) {
  return spec.base.parent_path() / (spec.base.stem().string() + "." + point_name(i) + ".toml");
}

void run_point(const ExperimentKinds& kinds, const SweepSpec& spec, const SweepPoint& point, long i, const SweepRunOptions& o) {
  const PointPaths p = paths_of(o.out, i);
  try {
    const std::string text = override_toml(spec.base_text, spec.base.string(), point);
    LoadedConfig loaded = load_config_text(kinds, text, point_config_file(spec, i));
    RunOptions ro;
    ro.out = p.ok;
    ro.plot = o.plot;
    ro.figure_formats = o.figure_formats;
    ro.quiet = true;
    run_config(loaded, ro);
  } catch (const std::exception& e) {  // refused config or a throwing run: recorded, the rest go on
    json parameters = json::object();
    for (const auto& [k, v] : point) parameters[k] = v;
    write_file_atomically(p.error, json{{"point", i}, {"parameters", parameters}, {"error", e.what()}}.dump(2) + "\n");
  }
}

// outputs["a"]["b"][2]["c"] for the key "a.b[2].c"; null when absent.
json output_at(const json& outputs, const std::string& key) {
  const json* v = &outputs;
  std::stringstream parts(key);
  for (std::string part; v && std::getline(parts, part, '.');) {
    const std::size_t bracket = part.find('[');
    const std::string name = part.substr(0, bracket);
    v = v->is_object() && v->contains(name) ? &(*v)[name] : nullptr;
    for (std::size_t b = bracket; v && b != std::string::npos; b = part.find('[', b + 1)) {
      const std::size_t i = std::stoul(part.substr(b + 1));
      v = v->is_array() && i < v->size() ? &(*v)[i] : nullptr;
    }
  }
  return v ? *v : json();
}

// One point's record for the table, from what is on disk.
json record_of(const SweepSpec& spec, const SweepPoint& point, long i, const fs::path& out) {
  const PointPaths p = paths_of(out, i);
  json r = {{"point", i}, {"parameters", json::object()}};
  for (const auto& [k, v] : point) r["parameters"][k] = v;
  if (fs::exists(p.error)) {
    r["success"] = false;
    r["status"] = json::parse(read_file(p.error).value_or("{}")).value("error", "error");
    return r;
  }
  const fs::path folder = fs::exists(p.ok / "summary.json") ? p.ok : p.failed;
  if (!fs::exists(folder / "summary.json")) {
    r["success"] = false;
    r["status"] = "not run";
    return r;
  }
  const json s = json::parse(read_file(folder / "summary.json").value_or("{}"));
  r["success"] = s["status"]["success"];
  r["status"] = s["status"]["message"];
  r["outputs"] = json::object();
  for (const auto& key : spec.outputs) {
    r["outputs"][key] = output_at(s["outputs"], key);
  }
  return r;
}

// A cell of sweep.csv: numbers and booleans (0/1) in numeric columns, strings (a choice of
// solver, a graph's name) in text columns; a missing value is NaN or empty text.
common::CsvTable::Cell cell(const json& v, bool text) {
  if (text) return v.is_string() ? v.get<std::string>() : v.is_null() ? std::string() : v.dump();
  if (v.is_number()) return v.get<double>();
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  return NAN;
}

void write_table(const SweepSpec& spec, const std::vector<json>& records, const fs::path& out) {
  std::vector<std::string> cols = {"point"};
  for (const auto& q : spec.parameters) cols.push_back(q.key);
  cols.push_back("success");
  for (const auto& k : spec.outputs) cols.push_back(k);
  // A column is text when any of its values is a string.
  std::vector<std::string> texts;
  for (const auto& q : spec.parameters)
    for (const auto& v : q.values)
      if (v.is_string()) {
        texts.push_back(q.key);
        break;
      }
  for (const auto& k : spec.outputs)
    for (const auto& r : records)
      if (r.contains("outputs") && r["outputs"][k].is_string()) {
        texts.push_back(k);
        break;
      }
  const auto is_text = [&](const std::string& c) { return std::find(texts.begin(), texts.end(), c) != texts.end(); };
  common::CsvTable table(cols, texts);
  std::ostringstream md;
  md << "| point |";
  for (std::size_t c = 1; c < cols.size(); ++c) md << " " << cols[c] << " |";
  md << " status |\n|";
  for (std::size_t c = 0; c <= cols.size(); ++c) md << "---|";
  md << "\n";
  for (const auto& r : records) {
    std::vector<common::CsvTable::Cell> row = {r["point"].get<double>()};
    md << "| " << point_name(r["point"].get<long>()) << " |";
    for (const auto& q : spec.parameters) {
      row.push_back(cell(r["parameters"][q.key], is_text(q.key)));
      md << " " << r["parameters"][q.key].dump() << " |";
    }
    row.push_back(r["success"].get<bool>() ? 1.0 : 0.0);
    md << " " << (r["success"].get<bool>() ? "yes" : "no") << " |";
    for (const auto& k : spec.outputs) {
      const json v = r.contains("outputs") ? r["outputs"][k] : json();
      row.push_back(cell(v, is_text(k)));
      md << " " << (v.is_null() ? "-" : v.dump()) << " |";
    }
    md << " " << r["status"].get<std::string>() << " |\n";
    table.add_cells(row);
  }
  write_file_atomically(out / "sweep.csv", table.to_csv());
  write_file_atomically(out / "sweep.md", md.str());
  json summary = {{"sweep", {{"file", spec.file.string()}, {"base", spec.base.string()}, {"description", spec.description},
                             {"mode", spec.mode}, {"points", records.size()}}},
                  {"provenance", provenance(spec.text + "\n" + spec.base_text, spec.seed)},
                  {"points", records}};
  write_file_atomically(out / "sweep.json", summary.dump(2) + "\n");
}

}  // namespace

SweepOutcome run_sweep(const ExperimentKinds& kinds, const SweepSpec& spec, const SweepRunOptions& o,
                       SweepCommunicator& comm) {
  const auto points = spec.points();
  const long n = static_cast<long>(points.size());
  // The first point's config must load: a wrong key or type fails the whole sweep up front.
  load_config_text(kinds, override_toml(spec.base_text, spec.base.string(), points.front()), point_config_file(spec, 0));
  if (comm.rank() == 0) {
    fs::create_directories(o.out / "points");
    for (const auto& e : fs::directory_iterator(o.out / "points"))  // a killed run's staging
      if (e.path().filename().string().rfind(".p", 0) == 0 && e.path().string().find(".partial-") != std::string::npos)
        fs::remove_all(e.path());
    write_file_atomically(o.out / spec.file.filename(), spec.text);
  }
  comm.barrier();

  SweepOutcome outcome;
  outcome.points = n;
  const std::vector<long> mine = rank_share(n, comm, [&](long i) { return paths_of(o.out, i).done(); }, &outcome.skipped);
  Progress progress(std::cerr, o.progress && comm.rank() == 0 && stderr_is_terminal(), mine.size(), "sweep points");
  run_on_threads(mine.size(), o.threads, [&](std::size_t k) {
    run_point(kinds, spec, points[static_cast<std::size_t>(mine[k])], mine[k], o);
    progress.step_with_rate();
  });
  outcome.ran = static_cast<long>(mine.size());
  comm.barrier();

  json own = json::array();
  for (long i : rank_items(n, comm)) own.push_back(record_of(spec, points[static_cast<std::size_t>(i)], i, o.out));
  const auto all = comm.gather(own.dump());
  if (comm.rank() != 0) return outcome;
  std::vector<json> records(static_cast<std::size_t>(n));
  for (const auto& text : all)
    for (auto& r : json::parse(text)) records[r["point"].get<std::size_t>()] = r;
  for (const auto& r : records) outcome.failed += r["success"].get<bool>() ? 0 : 1;
  write_table(spec, records, o.out);
  outcome.table = o.out / "sweep.csv";
  return outcome;
}

}  // namespace mast::experiments
