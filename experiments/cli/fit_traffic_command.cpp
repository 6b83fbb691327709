#include "mast/experiments/cli/fit_traffic_command.hpp"

#include <iomanip>
#include <iostream>

#include "mast/experiments/cli/mpi_communicator.hpp"
#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/config/config_table.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/runner/run_config.hpp"
#include "mast/experiments/traffic_fit/batch_runner.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_kinds.hpp"
#include "mast/fitting/traffic_data/trajectory_formats.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"

namespace mast::experiments {

CLI::App* add_fit_traffic_command(CLI::App& fit, FitTrafficArgs& args) {
  auto* t = fit.add_subcommand("traffic", "Lane-less traffic parameters from trajectories "
                                          "(--format csv: id,t,x,y; fcdata; songdo; ngsim; highd; fcd)");
  t->add_option("--data", args.data, "Trajectory file (replaces the config's [data] file; required "
                                     "without --all-vehicles)");
  t->add_option("--config", args.config, "traffic_fit config (TOML): windows, parameters, solver; "
                                         "with --all-vehicles a traffic_fit_batch config")->required();
  t->add_option("--format", args.format, "How to read FILE (default: the config's [data] format)")
      ->check(CLI::IsMember(fitting::trajectory_format_names()));
  t->add_option("--solver", args.solver, "Least-squares back-end, replacing the config's [fit] solver: ceres, "
                                         "ceres-dogleg, ipopt or nlopt-...")
      ->check(CLI::IsMember(solvers::least_squares_solver_names()));
  t->add_flag("--json", args.json, "Print one JSON object");
  t->add_flag("--all-vehicles", args.all_vehicles, "Fit every eligible vehicle of the recording on its own "
                                                   "(traffic_fit_batch config; needs --out; MPI ranks under mpirun)");
  t->add_option("--out", args.out, "With --all-vehicles: output folder (a killed run restarts in it)");
  t->add_option("--threads", args.threads, "With --all-vehicles: vehicles fitted at once in this process")
      ->check(CLI::Range(1, 1024));
  t->add_flag("--no-plot", args.no_plot, "With --all-vehicles: no figures");
  t->add_option("--figure-formats", args.figure_formats,
                "With --all-vehicles: png (default), and pdf and/or svg beside it, e.g. png,pdf,svg");
  t->add_flag("--no-progress", args.no_progress, "With --all-vehicles: no progress line, even on a terminal");
  return t;
}

namespace {

int run_all_vehicles(const FitTrafficArgs& args) {
  if (args.out.empty()) throw InputError("--all-vehicles needs --out DIR (the per-vehicle records go there)");
  const std::string formats = check_figure_formats(args.figure_formats);  // bad input before MPI_Init
  auto comm = make_sweep_communicator();  // before anything else: MPI_Init
  DataFileLog data_files;
  const ConfigTable root = ConfigTable::load(args.config);
  const ConfigTable head = root.table("experiment");
  const std::string kind = head.string("kind");
  if (kind != "traffic_fit_batch")
    throw InputError(args.config + ": experiment.kind = '" + kind +
                     "', mast fit traffic --all-vehicles needs 'traffic_fit_batch'");
  const std::string description = head.string_or("description", "");
  const auto seed = static_cast<std::uint64_t>(head.integer_or("seed", 0, Range::non_negative()));
  traffic_fit::BatchConfig c = traffic_fit::read_batch_config(root, args.data, args.format);
  if (!args.solver.empty()) {
    solvers::check_least_squares_solver(args.solver);
    c.fit.solver = args.solver;
    c.inputs_json["fit"]["solver"] = args.solver;
  }
  root.finish();
  traffic_fit::BatchRunOptions o;
  o.out = args.out;
  o.threads = args.threads;
  o.plot = !args.no_plot;
  o.figure_formats = formats;
  o.progress = !args.no_progress && !args.json;
  o.config_text = read_file(args.config).value_or("");
  if (!args.data.empty()) o.config_text += "\n# --data " + args.data + "\n";
  if (!args.format.empty()) o.config_text += "# --format " + args.format + "\n";
  if (!args.solver.empty()) o.config_text += "# --solver " + args.solver + "\n";
  o.summary_head = {{"schema_version", schema_version},
                    {"experiment", {{"kind", kind}, {"description", description}, {"config_file", args.config}}},
                    {"provenance", provenance(o.config_text, seed, data_files.files())},
                    {"inputs", c.inputs_json}};
  const traffic_fit::BatchOutcome r = traffic_fit::run_batch(c, o, *comm);
  if (comm->rank() != 0) return 0;
  if (args.json) {
    std::cout << nlohmann::json{{"vehicles", r.vehicles}, {"ran", r.ran}, {"done_before", r.done_before},
                                {"solved", r.solved}, {"failed", r.failed}, {"skipped", r.skipped},
                                {"ranks", comm->size()}, {"table", r.table.string()}}
                     .dump()
              << "\n";
  } else {
    (r.success ? std::cout : std::cerr) << (r.success ? "ok: " : "FAILED: ") << r.status << " (" << r.ran
                                        << " run now on rank 0, " << r.done_before << " done before) on "
                                        << comm->size() << " rank(s) -> " << r.table.string() << "\n";
  }
  return r.success ? 0 : 1;
}

}  // namespace

int run_fit_traffic_command(const FitTrafficArgs& args) {
  if (args.all_vehicles) return run_all_vehicles(args);
  if (args.data.empty()) throw InputError("mast fit traffic: --data FILE is required (or --all-vehicles)");
  if (!args.out.empty() || args.threads != 1 || args.no_plot || args.no_progress || args.figure_formats != "png")
    throw InputError("mast fit traffic: --out, --threads, --no-plot, --no-progress and --figure-formats are for "
                     "--all-vehicles (one window's fit writes nothing)");
  nlohmann::json inputs;
  DataFileLog data_files;  // the trajectory file the config (or --data) names
  const ExperimentResult r = run_traffic_fit(args.config, args.data, args.format, &inputs, args.solver);
  const auto& o = r.outputs;
  if (args.json) {
    nlohmann::json out = o;
    out["inputs"] = inputs;
    const std::string config_text = read_file(args.config).value_or("");
    const std::uint64_t seed = inputs.contains("fit") && inputs["fit"].contains("seed")
                                   ? inputs["fit"]["seed"].get<std::uint64_t>()
                                   : 0;
    out["provenance"] = provenance(config_text, seed, data_files.files());
    out["schema_version"] = schema_version;
    std::cout << out.dump(2) << "\n";
    return r.success ? 0 : 1;
  }
  std::cout << "status: " << r.status << " (" << o["solver"].get<std::string>() << ", "
            << o["evaluations"].get<int>() << " evaluations)\n";
  for (auto it = o["estimate"].begin(); it != o["estimate"].end(); ++it) {
    const auto& e = it.value();
    std::cout << "  " << std::left << std::setw(16) << it.key() << " = " << e["value"].get<double>() << " +- "
              << (e["stderr"].is_null() ? std::string("n/a") : std::to_string(e["stderr"].get<double>())) << " "
              << e["unit"].get<std::string>();
    if (e["flag"] != "none") std::cout << "  (" << e["flag"].get<std::string>() << ")";
    std::cout << "\n";
  }
  if (o.contains("idm")) {
    std::cout << "IDM baseline: " << o["idm"]["status"].get<std::string>();
    for (const auto& [name, flag] : o["idm"]["flags"].items())
      if (flag != "none") std::cout << ", " << name << ": " << flag.get<std::string>();
    std::cout << "\n";
  }
  for (const auto& w : o["windows"]) {
    std::cout << w["role"].get<std::string>() << " '" << w["name"].get<std::string>() << "': RMS X/Y (m) model "
              << w["model"]["x"]["rms_m"].get<double>() << " / " << w["model"]["y"]["rms_m"].get<double>()
              << ", constant velocity " << w["constant_velocity"]["x"]["rms_m"].get<double>() << " / "
              << w["constant_velocity"]["y"]["rms_m"].get<double>();
    if (w.contains("idm")) std::cout << ", IDM Y " << w["idm"]["y_rms_m"].get<double>();
    std::cout << "; gap relative: model " << w["model"]["gap_relative"];
    if (w.contains("idm")) std::cout << ", IDM " << w["idm"]["gap_relative"];
    std::cout << ", CV " << w["constant_velocity"]["gap_relative"] << "\n";
  }
  for (const auto& l : o["model_loses_to_cv"]) std::cout << "the model does not beat constant velocity in " << l.get<std::string>() << "\n";
  return r.success ? 0 : 1;
}

}  // namespace mast::experiments
