// Experiment configs from Python: any kind run in memory (a config given as text, or a dict that
// mast/__init__.py writes as TOML), and `run` exactly as `mast run` does, files and figures
// included.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/registry/shipped_kinds.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/runner/list_configs.hpp"
#include "mast/experiments/runner/run_config.hpp"
#include "mast/solvers/nlp/solver.hpp"
#include "mast/version.hpp"
#include "python_convert.hpp"
#include "python_json.hpp"

namespace py = pybind11;
namespace ex = mast::experiments;
namespace fs = std::filesystem;

namespace mast::experiments::python {
namespace {

py::dict run_text(const std::string& text, const std::string& source) {
  ex::LoadedConfig loaded = ex::load_config_text(ex::shipped_experiment_kinds(), text, source);
  const nlohmann::json inputs = loaded.experiment->inputs();
  ex::ExperimentResult r;
  {
    py::gil_scoped_release release;
    r = loaded.experiment->run();
  }
  py::dict tables, texts;
  for (const auto& t : r.tables) tables[py::str(fs::path(t.file).stem().string())] = table_dict(t.table);
  for (const auto& [file, content] : r.texts) texts[py::str(file)] = content;
  py::dict out;
  out["kind"] = loaded.kind->name;
  out["description"] = loaded.description;
  out["inputs"] = to_python(inputs);
  out["outputs"] = to_python(r.outputs);
  out["tables"] = tables;
  out["texts"] = texts;
  out["success"] = r.success;
  out["status"] = r.status;
  return out;
}

// Provenance's command line of a run from Python: "python" and sys.argv (the script and its
// arguments), or "library call" where there is no sys.argv (an embedded interpreter).
void record_python_command_line() {
  const py::module_ sys = py::module_::import("sys");
  if (!py::hasattr(sys, "argv")) return ex::set_command_line("library call");
  std::vector<std::string> args{"python"};
  for (const auto& a : sys.attr("argv")) args.push_back(py::str(a));
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  ex::set_command_line(static_cast<int>(argv.size()), argv.data());
}

py::object run_file(const fs::path& config, const fs::path& out_dir, bool plot) {
  record_python_command_line();
  ex::LoadedConfig loaded = ex::load_config(ex::shipped_experiment_kinds(), config);
  ex::RunOptions options;
  options.out = out_dir;
  options.plot = plot;
  options.quiet = true;
  ex::RunOutcome outcome;
  {
    py::gil_scoped_release release;
    outcome = ex::run_config(loaded, options);
  }
  py::object summary = to_python(outcome.summary);
  summary["out"] = outcome.out.string();
  return summary;
}

py::list shipped() {
  py::list out;
  const fs::path dir = ex::experiments_dir();
  for (const auto& c : ex::shipped_configs(ex::shipped_experiment_kinds(), dir)) {
    py::dict d;
    d["file"] = (dir.parent_path() / c.file).string();
    d["kind"] = c.kind;
    d["description"] = c.description;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_experiments(py::module_& m) {
  m.def("_run_config_text", &run_text, py::arg("text"), py::arg("source"));
  m.def("run", &run_file, py::arg("config_path"), py::arg("out_dir"), py::kw_only(), py::arg("plot") = true,
        R"(Runs an experiment config as `mast run CONFIG --out OUT_DIR` does: summary.json, CSV tables
and figures (unless plot=False) written atomically into out_dir (a failed experiment into
out_dir + '.failed', leaving earlier results alone). Returns the summary as a dict, with the
folder written under 'out'. Raises ValueError for a bad config (file:line:column, key, value).)");
  m.def("shipped_configs", &shipped,
        "The shipped experiment configs: a list of dicts with file (absolute path), kind, description.");
  m.def("experiments_dir", [] { return ex::experiments_dir().string(); },
        "The folder of the shipped configs, plot scripts and data (MAST_EXPERIMENTS_DIR overrides).");
  m.def("solver_names", &solvers::solver_names, "The NLP back-ends: 'ipopt', 'nlopt-slsqp', ...");
  m.attr("__version__") = MAST_VERSION_STRING;
}

}  // namespace mast::experiments::python
