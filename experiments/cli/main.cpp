// The `mast` command line. Exit codes (exit_status.hpp): 0 success, 1 a run, check or solve
// that failed, 2 bad input, 3 a file that cannot be read or written, 4 an internal error.
// --json (on every subcommand) prints results and errors as JSON on stdout; --quiet drops the
// progress and "ok" lines.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <thread>

#include "mast/experiments/cli/certify_command.hpp"
#include "mast/experiments/cli/exit_status.hpp"
#include "mast/experiments/cli/fit_command.hpp"
#include "mast/experiments/cli/fit_traffic_command.hpp"
#include "mast/experiments/cli/mintime_command.hpp"
#include "mast/experiments/cli/sweep_command.hpp"
#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/progress.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/runner/list_configs.hpp"
#include "mast/experiments/runner/run_config.hpp"
#include "mast/experiments/runner/suite.hpp"
#include "mast/experiments/sweep/toml_override.hpp"

namespace ex = mast::experiments;

int main(int argc, char** argv) {
  ex::set_command_line(argc, argv);  // for the provenance of every result this process writes
  CLI::App app{"mast: min-max time pursuit, consensus, quadrotor tuning and lane-less traffic, "
               "posed as optimisation problems"};
  app.require_subcommand(0, 1);
  bool show_version = false;
  app.add_flag("--version", show_version, "Print the version and git revision");
  // Given before or after the subcommand (fallthrough); subcommands with their own --json keep it.
  bool json = false, quiet = false;
  app.add_flag("--json", json, "Print results, and errors, as one JSON object on stdout");
  app.add_flag("--quiet", quiet, "No progress and no 'ok' lines (errors and warnings still go to stderr)");
  app.fallthrough();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  std::string config_path, out_dir;
  bool no_plot = false;
  auto* run = app.add_subcommand("run", "Run an experiment config; writes summary.json, CSVs, figures");
  run->add_option("config", config_path, "Experiment config (TOML)")->required();
  run->add_option("--out", out_dir, "Output folder (default: results/<config name>)");
  run->add_flag("--no-plot", no_plot, "Skip the plotting step");
  std::string figure_formats = "png";
  const char* formats_help = "Figure formats: png (default; always drawn), and pdf and/or svg beside it, e.g. png,pdf,svg";
  run->add_option("--figure-formats", figure_formats, formats_help);
  std::vector<std::string> overrides;
  run->add_option("--set", overrides,
                  "Override a config key, KEY=VALUE (repeatable; dotted keys, [i] for array elements, "
                  "as in sweep files); the results keep the config as run");

  std::string validate_path;
  auto* validate = app.add_subcommand("validate", "Check a config without running it");
  validate->add_option("config", validate_path, "Experiment config (TOML)")->required();

  auto* list = app.add_subcommand("list", "List the shipped experiment configs");

  ex::MintimeArgs mintime_args;
  auto* mintime = ex::add_mintime_command(app, mintime_args);

  ex::FitArgs fit_args;
  auto* fit_ktheta = ex::add_fit_command(app, fit_args);
  ex::FitTrafficArgs fit_traffic_args;
  auto* fit_traffic = ex::add_fit_traffic_command(*ex::fit_parent(app), fit_traffic_args);

  ex::CertifyArgs certify_args;
  auto* certify = ex::add_certify_command(app, certify_args);

  ex::SweepArgs sweep_args;
  sweep_args.threads = cores;
  auto* sweep = ex::add_sweep_command(app, sweep_args);

  ex::SuiteOptions suite_options;
  std::string suite_out = "results";
  bool suite_no_plot = false;
  auto* suite = app.add_subcommand("suite", "Run every shipped config and sweep; write an index report (index.md)");
  suite->add_option("--out", suite_out, "Output folder (default: results)");
  suite_options.threads = cores;
  suite->add_option("--threads", suite_options.threads, "Configs run at once (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  suite->add_option("--only", suite_options.only, "Run only configs whose path contains one of these");
  suite->add_flag("--no-plot", suite_no_plot, "Skip the plotting steps");
  std::string suite_figure_formats = "png";
  suite->add_option("--figure-formats", suite_figure_formats, formats_help);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return ex::report_error(json, ex::exit_bad_input, e.what());
  }
  json = json || mintime_args.json || fit_args.json || fit_traffic_args.json || certify_args.json;
  mintime_args.json = fit_args.json = fit_traffic_args.json = certify_args.json = json;
  // Progress lines (on a terminal only) for long single runs; the suite and sweeps run configs
  // in parallel threads and report per config or point themselves.
  ex::set_progress_allowed(!quiet && !json && !*suite && !*sweep);

  try {
    if (show_version) {
      if (json) {
        std::cout << nlohmann::json{{"version", ex::mast_version()}, {"git_revision", ex::git_revision()}}.dump() << "\n";
      } else {
        std::cout << "mast " << ex::mast_version() << " (git " << ex::git_revision() << ")\n";
      }
      return ex::exit_ok;
    }
    if (*run) {
      const std::string formats = ex::check_figure_formats(figure_formats);  // bad input before any work
      std::vector<std::pair<std::string, nlohmann::json>> values;
      for (const auto& o : overrides) values.push_back(ex::parse_key_value(o));
      ex::LoadedConfig loaded = ex::load_config(config_path, values);
      ex::RunOptions options;
      options.out = out_dir;
      options.plot = !no_plot;
      options.quiet = quiet || json;
      options.figure_formats = formats;
      const ex::RunOutcome r = ex::run_config(loaded, options);
      if (json) {
        std::cout << nlohmann::json{{"success", r.success}, {"status", r.status}, {"kind", loaded.kind->name},
                                    {"out", r.out.string()}}
                         .dump()
                  << "\n";
      }
      return r.success ? ex::exit_ok : ex::exit_failed;
    }
    if (*validate) {
      ex::LoadedConfig loaded = ex::load_config(validate_path);
      if (json) {
        std::cout << nlohmann::json{{"valid", true}, {"file", validate_path}, {"kind", loaded.kind->name}}.dump()
                  << "\n";
      } else {
        std::cout << validate_path << ": valid " << loaded.kind->name << " config\n";
      }
      return ex::exit_ok;
    }
    if (*list) {
      const std::filesystem::path dir = ex::experiments_dir();
      nlohmann::json configs = nlohmann::json::array();
      for (const auto& c : ex::shipped_configs(dir)) {
        if (json) {
          configs.push_back({{"file", c.file.string()}, {"kind", c.kind}, {"description", c.description}});
        } else {
          std::cout << c.file.string() << "  [" << c.kind << "]  " << c.description << "\n";
        }
      }
      if (json) std::cout << nlohmann::json{{"experiments_dir", dir.string()}, {"configs", configs}}.dump() << "\n";
      return ex::exit_ok;
    }
    if (*mintime) return ex::run_mintime_command(mintime_args);
    if (*fit_ktheta) return ex::run_fit_command(fit_args);
    if (*fit_traffic) return ex::run_fit_traffic_command(fit_traffic_args);
    if (*certify) return ex::run_certify_command(certify_args);
    if (*sweep) {
      sweep_args.json = json;
      sweep_args.no_progress = sweep_args.no_progress || quiet || json;
      return ex::run_sweep_command(sweep_args);
    }
    if (*suite) {
      suite_options.out = suite_out;
      suite_options.plot = !suite_no_plot;
      suite_options.figure_formats = ex::check_figure_formats(suite_figure_formats);
      const ex::SuiteOutcome r = ex::run_suite(ex::experiments_dir(), suite_options);
      if (json) {
        std::cout << nlohmann::json{{"configs", r.configs}, {"failed", r.failed}, {"index", r.index.string()}}.dump()
                  << "\n";
      } else if (r.failed) {
        std::cerr << "FAILED: " << r.configs << " configs, " << r.failed << " failed; report " << r.index.string()
                  << "\n";
      } else if (!quiet) {
        std::cout << "ok: " << r.configs << " configs, 0 failed; report " << r.index.string() << "\n";
      }
      return r.failed ? ex::exit_failed : ex::exit_ok;
    }
    std::cout << app.help();
    return ex::exit_ok;
  } catch (const ex::InputError& e) {
    return ex::report_error(json, ex::exit_bad_input, e.what());
  } catch (const std::invalid_argument& e) {  // the library's input validation
    return ex::report_error(json, ex::exit_bad_input, e.what());
  } catch (const ex::IoError& e) {
    return ex::report_error(json, ex::exit_io, e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    return ex::report_error(json, ex::exit_io, e.what());
  } catch (const std::exception& e) {
    return ex::report_error(json, ex::exit_internal, std::string("internal error: ") + e.what());
  }
}
