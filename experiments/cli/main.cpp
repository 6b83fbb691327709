// The `mast` command line. Exit codes (exit_status.hpp): 0 success, 1 a run, check or solve
// that failed, 2 bad input, 3 a file that cannot be read or written, 4 an internal error.
// --json (on every subcommand) prints results and errors as JSON on stdout; --quiet drops the
// progress and "ok" lines.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <thread>

#include "mast/common/assert.hpp"
#include "mast/experiments/cli/certify_command.hpp"
#include "mast/experiments/cli/check_certificate_command.hpp"
#include "mast/experiments/cli/exit_status.hpp"
#include "mast/experiments/cli/fit_command.hpp"
#include "mast/experiments/cli/fit_traffic_command.hpp"
#include "mast/experiments/cli/mintime_command.hpp"
#include "mast/experiments/cli/run_command.hpp"
#include "mast/experiments/cli/suite_command.hpp"
#include "mast/experiments/cli/sweep_command.hpp"
#include "mast/experiments/cli/traffic_scale_command.hpp"
#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/registry/shipped_kinds.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/progress.hpp"
#include "mast/experiments/results/provenance.hpp"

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

  ex::RunArgs run_args;
  auto* run = ex::add_run_command(app, run_args);
  ex::ValidateArgs validate_args;
  auto* validate = ex::add_validate_command(app, validate_args);
  ex::ListArgs list_args;
  auto* list = ex::add_list_command(app, list_args);

  ex::MintimeArgs mintime_args;
  auto* mintime = ex::add_mintime_command(app, mintime_args);

  ex::FitArgs fit_args;
  auto* fit_ktheta = ex::add_fit_command(app, fit_args);
  ex::FitTrafficArgs fit_traffic_args;
  auto* fit_traffic = ex::add_fit_traffic_command(*ex::fit_parent(app), fit_traffic_args);

  ex::CertifyArgs certify_args;
  auto* certify = ex::add_certify_command(app, certify_args);
  ex::CheckCertificateArgs check_certificate_args;
  auto* check_certificate = ex::add_check_certificate_command(app, check_certificate_args);

  ex::SweepArgs sweep_args;
  sweep_args.threads = cores;
  auto* sweep = ex::add_sweep_command(app, sweep_args);

  ex::SuiteArgs suite_args;
  suite_args.threads = cores;
  auto* suite = ex::add_suite_command(app, suite_args);
  ex::TrafficScaleArgs traffic_scale_args;
  auto* traffic_scale = ex::add_traffic_scale_command(app, traffic_scale_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return ex::report_error(json, ex::exit_bad_input, e.what());
  }
  json = json || mintime_args.json || fit_args.json || fit_traffic_args.json || certify_args.json ||
         check_certificate_args.json;
  mintime_args.json = fit_args.json = fit_traffic_args.json = certify_args.json = check_certificate_args.json = json;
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
    // The front door owns the registry of experiment kinds and hands it to the harness.
    const ex::ExperimentKinds& kinds = ex::shipped_experiment_kinds();
    run_args.json = validate_args.json = list_args.json = suite_args.json = json;
    run_args.quiet = suite_args.quiet = quiet;
    if (*run) return ex::run_run_command(run_args, kinds);
    if (*validate) return ex::run_validate_command(validate_args, kinds);
    if (*list) return ex::run_list_command(list_args, kinds);
    if (*mintime) return ex::run_mintime_command(mintime_args);
    if (*fit_ktheta) return ex::run_fit_command(fit_args);
    if (*fit_traffic) return ex::run_fit_traffic_command(fit_traffic_args);
    if (*certify) return ex::run_certify_command(certify_args);
    if (*check_certificate) return ex::run_check_certificate_command(check_certificate_args);
    if (*sweep) {
      sweep_args.json = json;
      sweep_args.no_progress = sweep_args.no_progress || quiet || json;
      return ex::run_sweep_command(sweep_args, kinds);
    }
    if (*suite) return ex::run_suite_command(suite_args, kinds);
    if (*traffic_scale) {
      traffic_scale_args.json = json;
      traffic_scale_args.quiet = quiet;
      return ex::run_traffic_scale_command(traffic_scale_args);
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
  } catch (const mast::common::InternalError& e) {  // MAST_ASSERT: the message says it is a bug
    return ex::report_error(json, ex::exit_internal, e.what());
  } catch (const std::exception& e) {
    return ex::report_error(json, ex::exit_internal, std::string("internal error: ") + e.what());
  }
}
