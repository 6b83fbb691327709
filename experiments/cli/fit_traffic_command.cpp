#include "mast/experiments/cli/fit_traffic_command.hpp"

#include <iomanip>
#include <iostream>

#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_kinds.hpp"
#include "mast/fitting/traffic_data/trajectory_formats.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"

namespace mast::experiments {

CLI::App* add_fit_traffic_command(CLI::App& fit, FitTrafficArgs& args) {
  auto* t = fit.add_subcommand("traffic", "Lane-less traffic parameters from trajectories "
                                          "(--format csv: id,t,x,y; fcdata; songdo; ngsim; highd; fcd)");
  t->add_option("--data", args.data, "Trajectory file (replaces the config's [data] file)")->required();
  t->add_option("--config", args.config, "traffic_fit config (TOML): windows, parameters, solver")->required();
  t->add_option("--format", args.format, "How to read FILE (default: the config's [data] format)")
      ->check(CLI::IsMember(fitting::trajectory_format_names()));
  t->add_option("--solver", args.solver, "Least-squares back-end, replacing the config's [fit] solver: ceres, "
                                         "ceres-dogleg, ipopt or nlopt-...")
      ->check(CLI::IsMember(solvers::least_squares_solver_names()));
  t->add_flag("--json", args.json, "Print one JSON object");
  return t;
}

int run_fit_traffic_command(const FitTrafficArgs& args) {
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
