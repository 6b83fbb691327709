#include "mast/experiments/cli/suite_command.hpp"

#include <iostream>

#include "mast/experiments/cli/exit_status.hpp"
#include "mast/experiments/cli/run_command.hpp"
#include "mast/experiments/runner/list_configs.hpp"
#include "mast/experiments/runner/run_config.hpp"
#include "mast/experiments/runner/suite.hpp"

namespace mast::experiments {

CLI::App* add_list_command(CLI::App& app, ListArgs&) {
  return app.add_subcommand("list", "List the shipped experiment configs");
}

int run_list_command(const ListArgs& a, const ExperimentKinds& kinds) {
  const std::filesystem::path dir = experiments_dir();
  nlohmann::json configs = nlohmann::json::array();
  for (const auto& c : shipped_configs(kinds, dir)) {
    if (a.json) {
      configs.push_back({{"file", c.file.string()}, {"kind", c.kind}, {"description", c.description}});
    } else {
      std::cout << c.file.string() << "  [" << c.kind << "]  " << c.description << "\n";
    }
  }
  if (a.json) std::cout << nlohmann::json{{"experiments_dir", dir.string()}, {"configs", configs}}.dump() << "\n";
  return exit_ok;
}

CLI::App* add_suite_command(CLI::App& app, SuiteArgs& a) {
  auto* suite = app.add_subcommand("suite", "Run every shipped config and sweep; write an index report (index.md)");
  suite->add_option("--out", a.out, "Output folder (default: results)");
  suite->add_option("--threads", a.threads, "Configs run at once (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  suite->add_option("--only", a.only, "Run only configs whose path contains one of these");
  suite->add_flag("--no-plot", a.no_plot, "Skip the plotting steps");
  suite->add_option("--figure-formats", a.figure_formats, kFigureFormatsHelp);
  return suite;
}

int run_suite_command(const SuiteArgs& a, const ExperimentKinds& kinds) {
  SuiteOptions o;
  o.out = a.out;
  o.threads = a.threads;
  o.only = a.only;
  o.plot = !a.no_plot;
  o.figure_formats = check_figure_formats(a.figure_formats);
  o.quiet = a.quiet || a.json;
  const SuiteOutcome r = run_suite(kinds, experiments_dir(), o);
  if (a.json) {
    std::cout << nlohmann::json{{"configs", r.configs}, {"failed", r.failed}, {"index", r.index.string()}}.dump()
              << "\n";
  } else if (r.failed) {
    std::cerr << "FAILED: " << r.configs << " configs, " << r.failed << " failed; report " << r.index.string()
              << "\n";
  } else if (!a.quiet) {
    std::cout << "ok: " << r.configs << " configs, 0 failed; report " << r.index.string() << "\n";
  }
  return r.failed ? exit_failed : exit_ok;
}

}  // namespace mast::experiments
