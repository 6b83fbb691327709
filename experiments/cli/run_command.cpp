#include "mast/experiments/cli/run_command.hpp"

#include <iostream>

#include "mast/experiments/cli/exit_status.hpp"
#include "mast/experiments/runner/run_config.hpp"
#include "mast/experiments/sweep/toml_override.hpp"

namespace mast::experiments {

CLI::App* add_run_command(CLI::App& app, RunArgs& a) {
  auto* run = app.add_subcommand("run", "Run an experiment config; writes summary.json, CSVs, figures");
  run->add_option("config", a.config, "Experiment config (TOML)")->required();
  run->add_option("--out", a.out, "Output folder (default: results/<config name>)");
  run->add_flag("--no-plot", a.no_plot, "Skip the plotting step");
  run->add_option("--figure-formats", a.figure_formats, kFigureFormatsHelp);
  run->add_option("--set", a.overrides,
                  "Override a config key, KEY=VALUE (repeatable; dotted keys, [i] for array elements, "
                  "as in sweep files); the results keep the config as run");
  return run;
}

int run_run_command(const RunArgs& a, const ExperimentKinds& kinds) {
  const std::string formats = check_figure_formats(a.figure_formats);  // bad input before any work
  std::vector<std::pair<std::string, nlohmann::json>> values;
  for (const auto& o : a.overrides) values.push_back(parse_key_value(o));
  LoadedConfig loaded = load_config(kinds, a.config, values);
  RunOptions options;
  options.out = a.out;
  options.plot = !a.no_plot;
  options.quiet = a.quiet || a.json;
  options.figure_formats = formats;
  const RunOutcome r = run_config(loaded, options);
  if (a.json) {
    std::cout << nlohmann::json{{"success", r.success}, {"status", r.status}, {"kind", loaded.kind->name},
                                {"out", r.out.string()}}
                     .dump()
              << "\n";
  }
  return r.success ? exit_ok : exit_failed;
}

CLI::App* add_validate_command(CLI::App& app, ValidateArgs& a) {
  auto* validate = app.add_subcommand("validate", "Check a config without running it");
  validate->add_option("config", a.config, "Experiment config (TOML)")->required();
  return validate;
}

int run_validate_command(const ValidateArgs& a, const ExperimentKinds& kinds) {
  const LoadedConfig loaded = load_config(kinds, a.config);
  if (a.json) {
    std::cout << nlohmann::json{{"valid", true}, {"file", a.config}, {"kind", loaded.kind->name}}.dump() << "\n";
  } else {
    std::cout << a.config << ": valid " << loaded.kind->name << " config\n";
  }
  return exit_ok;
}

}  // namespace mast::experiments
