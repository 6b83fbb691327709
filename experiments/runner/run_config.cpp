#include "mast/experiments/runner/run_config.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <dlfcn.h>
#include <sys/wait.h>

#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/sweep/toml_override.hpp"
#include "mast/common/assert.hpp"
#include "mast/common/text.hpp"

namespace mast::experiments {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> kind_names(const ExperimentKinds& kinds) {
  std::vector<std::string> names;
  for (const auto& k : kinds) names.push_back(k.name);
  return names;
}

const ExperimentKind& kind_named(const ExperimentKinds& kinds, const std::string& name) {
  for (const auto& k : kinds) {
    if (k.name == name) return k;
  }
  MAST_UNREACHABLE("unregistered experiment kind " + name);
}

}  // namespace

std::string check_figure_formats(const std::string& list) {
  std::vector<std::string> formats{"png"};
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    const std::string f = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (f != "png" && f != "pdf" && f != "svg") {
      throw InputError("figure formats '" + list + "': " + (f.empty() ? std::string("empty entry") : "'" + f + "'") +
                       " is not a figure format (expected a comma-separated list of png, pdf, svg)");
    }
    if (std::find(formats.begin(), formats.end(), f) == formats.end()) formats.push_back(f);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return common::join(formats, ",");
}

void draw_figures(const std::string& script, const fs::path& folder, const std::string& formats) {
  const fs::path path = experiments_dir() / "plot" / script;
  const char* python_env = std::getenv("MAST_PYTHON");
  const std::string python = python_env ? python_env : "/usr/bin/python3";
  // The formats go in the command's own environment, so runs in parallel threads never share it.
  const std::string cmd = "MAST_FIGURE_FORMATS=" + common::shell_quote(check_figure_formats(formats)) + " " +
                          common::shell_quote(python) + " " + common::shell_quote(path.string()) + " " +
                          common::shell_quote(folder.string());
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    throw std::runtime_error("plotting step failed (exit " +
                             std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : rc) + "): " + cmd);
  }
}

fs::path experiments_dir() {
  if (const char* dir = std::getenv("MAST_EXPERIMENTS_DIR")) return dir;
  // Relative to this library's own file: <libdir>/MAST_LIB_TO_EXPERIMENTS, the same in the
  // build tree (a link to the sources) and in any install prefix, wherever it was moved.
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&experiments_dir), &info) == 0 || info.dli_fname == nullptr) {
    throw std::runtime_error("cannot locate the mast library to find the shipped configs; set MAST_EXPERIMENTS_DIR");
  }
  const fs::path lib = fs::weakly_canonical(fs::path(info.dli_fname));
  const fs::path dir = (lib.parent_path() / MAST_LIB_TO_EXPERIMENTS).lexically_normal();
  if (!fs::is_directory(dir)) {
    throw std::runtime_error("the shipped configs are not where the mast library " + lib.string() +
                             " expects them (" + dir.string() + "); set MAST_EXPERIMENTS_DIR");
  }
  return fs::canonical(dir);  // in the build tree, the source folder the link points at
}

LoadedConfig load_config(const ExperimentKinds& kinds, const fs::path& file,
                         const std::vector<std::pair<std::string, nlohmann::json>>& overrides) {
  const auto text = read_file(file);
  if (!text) throw InputError(file.string() + ": cannot open config file");
  return load_config_text(kinds, overrides.empty() ? *text : override_toml(*text, file.string(), overrides), file);
}

LoadedConfig load_config_text(const ExperimentKinds& kinds, const std::string& text, const fs::path& file) {
  LoadedConfig loaded;
  loaded.file = file;
  loaded.text = text;
  DataFileLog data_files;  // the data files the kind reads while parsing
  ConfigTable root = ConfigTable::parse(loaded.text, file.string());  // hash and copy match what ran
  const ConfigTable head = root.table("experiment");
  loaded.kind = &kind_named(kinds, head.choice("kind", kind_names(kinds)));
  loaded.description = head.string_or("description", loaded.kind->description);
  loaded.seed = static_cast<std::uint64_t>(head.integer_or("seed", 0, Range::non_negative()));
  loaded.experiment = loaded.kind->parse(root);
  root.finish();
  loaded.data_files = data_files.files();
  return loaded;
}

RunOutcome run_config(LoadedConfig& config, const RunOptions& options) {
  using clock = std::chrono::steady_clock;
  const fs::path out = options.out.empty() ? fs::path("results") / config.file.stem() : options.out;
  nlohmann::json summary;
  summary["schema_version"] = schema_version;
  summary["experiment"] = {{"kind", config.kind->name},
                           {"description", config.description},
                           {"config_file", config.file.string()}};
  summary["provenance"] = provenance(config.text, config.seed, config.data_files);
  summary["inputs"] = config.experiment->inputs();

  StagedOutput staged(out);
  const auto t0 = clock::now();
  ExperimentResult result = config.experiment->run();
  const auto t1 = clock::now();
  nlohmann::json files = nlohmann::json::array();
  for (const auto& t : result.tables) {
    staged.write(t.file, t.table.to_csv());
    files.push_back(t.file);
  }
  for (const auto& [file, content] : result.texts) {
    staged.write(file, content);
    files.push_back(file);
  }
  staged.write(fs::path(config.file).filename().string(), config.text);  // the exact config run
  double plot_s = 0;
  nlohmann::json figures = nlohmann::json::array();
  nlohmann::json plot_error;  // null, or why the figures are missing: the results are kept
  if (options.plot && !config.kind->plot_script.empty()) {
    try {
      draw_figures(config.kind->plot_script, staged.staging(), options.figure_formats);
    } catch (const std::runtime_error& e) {
      plot_error = e.what();
      std::cerr << "mast: warning: " << config.file.string() << ": figures not drawn, results kept: " << e.what()
                << "\n";
    }
    plot_s = std::chrono::duration<double>(clock::now() - t1).count();
    for (const auto& entry : fs::directory_iterator(staged.staging())) {
      const auto ext = entry.path().extension();
      if (ext == ".png" || ext == ".svg" || ext == ".pdf") figures.push_back(entry.path().filename().string());
    }
  }
  summary["outputs"] = result.outputs;
  summary["status"] = {{"success", result.success}, {"message", result.status}};
  summary["files"] = {{"tables", files}, {"figures", figures}};
  if (!plot_error.is_null()) summary["figures_error"] = plot_error;
  summary["timings_s"] = {{"run", std::chrono::duration<double>(t1 - t0).count()},
                          {"plot", plot_s}};
  staged.write("summary.json", summary.dump(2) + "\n");  // last: its presence means complete
  // A failed experiment is kept for inspection, but never in place of earlier good results.
  const fs::path target = result.success ? out : fs::path(out.string() + ".failed");
  staged.commit_to(target);
  if (!options.quiet) {  // a failure on stderr, so stdout holds only what succeeded
    (result.success ? std::cout : std::cerr) << (result.success ? "ok: " : "FAILED: ") << config.kind->name << " -> "
                                             << target.string() << " (" << result.status << ")\n";
  }
  return {result.success, result.status, target, std::move(summary)};
}

}  // namespace mast::experiments
