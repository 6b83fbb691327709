#include "mast/experiments/runner/suite.hpp"

#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/runner/list_configs.hpp"
#include "mast/experiments/runner/run_config.hpp"
#include "mast/experiments/sweep/sweep_runner.hpp"

namespace mast::experiments {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Entry {
  ShippedConfig config;
  fs::path folder;        // relative to out: <folder>/<name>
  bool success = false;
  std::string status;
  double seconds = 0;
};

void run_entry(const ExperimentKinds& kinds, Entry& e, const fs::path& root, const SuiteOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path file = root.parent_path() / e.config.file, out = o.out / e.folder;
  try {
    if (e.config.kind == "sweep") {
      SweepRunOptions so;
      so.out = out;
      so.progress = false;
      SweepCommunicator one;
      const SweepOutcome r = run_sweep(kinds, load_sweep(file), so, one);
      if (o.plot) draw_sweep_figure(out, o.figure_formats);
      e.success = r.failed == 0;
      e.status = std::to_string(r.points) + " points, " + std::to_string(r.failed) + " failed";
    } else {
      LoadedConfig loaded = load_config(kinds, file);
      RunOptions ro;
      ro.out = out;
      ro.plot = o.plot;
      ro.quiet = true;
      ro.figure_formats = o.figure_formats;
      const RunOutcome r = run_config(loaded, ro);
      e.success = r.success;
      e.status = r.status;
    }
  } catch (const std::exception& x) {
    e.success = false;
    e.status = x.what();
  }
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A results folder's part of the report: its Markdown tables, figures and CSV files.
void describe(std::ostream& md, const Entry& e, const fs::path& out) {
  md << "\n## " << e.folder.generic_string() << "\n\n" << e.config.description << " (`" << e.config.kind << "`, config `"
     << e.config.file.generic_string() << "`): **" << (e.success ? "ok" : "FAILED") << "**, " << e.status << ", "
     << static_cast<int>(e.seconds * 10 + 0.5) / 10.0 << " s.\n";
  fs::path folder = out / e.folder;
  if (!fs::exists(folder) && fs::exists(folder.string() + ".failed")) folder = folder.string() + ".failed";
  if (!fs::is_directory(folder)) return;
  const std::string rel = fs::relative(folder, out).generic_string();
  std::vector<fs::path> texts, figures, tables;
  for (const auto& f : fs::directory_iterator(folder)) {
    const auto ext = f.path().extension();
    if (ext == ".md") texts.push_back(f.path());
    if (ext == ".png" || ext == ".svg") figures.push_back(f.path());
    if (ext == ".csv") tables.push_back(f.path());
  }
  for (auto* v : {&texts, &figures, &tables}) std::sort(v->begin(), v->end());
  for (const auto& t : texts) {
    const std::string text = read_file(t).value_or("");
    // A sweep's table can be long: its first 25 rows here, the rest in the file.
    std::istringstream lines(text);
    std::ostringstream head;
    int n = 0;
    for (std::string line; std::getline(lines, line) && n < 27; ++n) head << line << "\n";
    md << "\n" << head.str();
    if (n == 27) md << "\n(first 25 rows; all in [" << t.filename().string() << "](" << rel << "/" << t.filename().string() << "))\n";
  }
  for (const auto& f : figures) md << "\n![" << f.filename().string() << "](" << rel << "/" << f.filename().string() << ")\n";
  if (!tables.empty()) {
    md << "\nTables:";
    for (const auto& t : tables) md << " [" << t.filename().string() << "](" << rel << "/" << t.filename().string() << ")";
    md << "\n";
  }
}

}  // namespace

void draw_sweep_figure(const fs::path& sweep_out, const std::string& formats) {
  draw_figures("sweep.py", sweep_out, formats);
}

SuiteOutcome run_suite(const ExperimentKinds& kinds, const fs::path& experiments, const SuiteOptions& o) {
  std::vector<Entry> entries;
  for (const auto& c : shipped_configs(kinds, experiments)) {
    bool wanted = o.only.empty();
    for (const auto& s : o.only) wanted = wanted || c.file.generic_string().find(s) != std::string::npos;
    if (!wanted) continue;
    Entry e;
    e.config = c;
    e.folder = fs::relative(c.file, "experiments").replace_extension();
    entries.push_back(std::move(e));
  }
  fs::create_directories(o.out);
  std::atomic<std::size_t> next{0};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t k; (k = next++) < entries.size();) {
      run_entry(kinds, entries[k], experiments, o);
      const Entry& e = entries[k];
      if (e.success && o.quiet) continue;
      std::lock_guard lock(print);
      std::ostream& os = e.success ? std::cout : std::cerr;
      os << (e.success ? "ok" : "FAILED") << ": " << e.config.file.generic_string() << " (" << e.status << ", "
         << static_cast<int>(e.seconds * 10 + 0.5) / 10.0 << " s)\n"
         << std::flush;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, o.threads); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  SuiteOutcome outcome;
  outcome.configs = static_cast<int>(entries.size());
  const json prov = provenance("", 0);
  std::ostringstream md;
  md << "# mast experiment suite\n\nmast " << prov["mast_version"].get<std::string>() << ", git "
     << prov["git_revision"].get<std::string>() << ", run " << prov["started_utc"].get<std::string>() << "; libraries:";
  for (const auto& [name, version] : prov["libraries"].items()) md << " " << name << " " << version.get<std::string>();
  md << ".\nEach section shows a run's own tables (the thesis's numbers beside mast's where the thesis has them), "
        "its figures and links to its CSV files.\n\n| config | kind | status | time (s) |\n|---|---|---|---|\n";
  for (const auto& e : entries) {
    outcome.failed += e.success ? 0 : 1;
    std::string anchor = e.folder.generic_string();
    anchor.erase(std::remove(anchor.begin(), anchor.end(), '/'), anchor.end());  // GitHub drops the slash
    md << "| [" << e.folder.generic_string() << "](#" << anchor << ") | " << e.config.kind << " | "
       << (e.success ? "ok" : "FAILED") << " | " << static_cast<int>(e.seconds * 10 + 0.5) / 10.0 << " |\n";
  }
  for (const auto& e : entries) describe(md, e, o.out);
  outcome.index = o.out / "index.md";
  write_file_atomically(outcome.index, md.str());
  return outcome;
}

}  // namespace mast::experiments
