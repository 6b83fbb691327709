#include "mast/experiments/cli/fit_command.hpp"

#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/fitting/data/flight_log.hpp"
#include "mast/fitting/k_theta/fit_k_theta.hpp"

namespace mast::experiments {
namespace {

problems::KThetaAxisData axis_data(const fitting::FlightLog& log, char axis) {
  problems::KThetaAxisData d;
  const Eigen::VectorXd& pos = axis == 'x' ? log.x : log.y;
  const Eigen::VectorXd& cmd = axis == 'x' ? log.pitch_cmd : log.roll_cmd;
  d.t.assign(log.t.data(), log.t.data() + log.t.size());
  d.position.assign(pos.data(), pos.data() + pos.size());
  d.command.assign(cmd.data(), cmd.data() + cmd.size());
  return d;
}

// Each parameter's uncertainty flag (solvers/least_squares/uncertainty.hpp), by name.
nlohmann::json flags(const fitting::KThetaEstimate& e) {
  static constexpr const char* names[] = {"k_theta", "lag", "initial_position", "initial_velocity"};
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t j = 0; j < e.uncertainty.flags.size(); ++j) out[names[j]] = solvers::to_string(e.uncertainty.flags[j]);
  return out;
}

nlohmann::json to_json(char axis, const fitting::KThetaEstimate& e) {
  constexpr double per_degree = std::numbers::pi / 180;
  return {{"axis", std::string(1, axis)},
          {"k_theta", e.k_theta},
          {"stderr", e.k_theta_stderr},
          {"rmse", e.rmse},
          {"k_theta_per_degree", e.k_theta * per_degree},
          {"stderr_per_degree", e.k_theta_stderr * per_degree},
          {"lag_s", e.lag},
          {"lag_stderr_s", e.lag_stderr},
          {"rows", e.rows},
          {"flags", flags(e)},
          {"status", std::string(solvers::to_string(e.solve.status))},
          {"solver", e.solve.solver},
          {"residual_evaluations", e.solve.residual_evaluations},
          {"solver_message", e.solve.solver_message},
          {"message", e.solve.message}};
}

}  // namespace

CLI::App* add_fit_command(CLI::App& app, FitArgs& args) {
  auto* fit = app.add_subcommand("fit", "Identify model parameters from data");
  auto* kt = fit->add_subcommand("ktheta", "k_theta (m/s^2 per rad) from a flight log CSV "
                                           "(columns t,x,y,pitch_cmd,roll_cmd)");
  kt->add_option("--log", args.log, "Flight log CSV (s, m, m, rad, rad)")->required();
  kt->add_option("--axis", args.axis, "x (from pitch_cmd) or y (from roll_cmd); default both")
      ->check(CLI::IsMember({"x", "y"}));
  kt->add_option("--solver", args.solver, "Least-squares back-end: ceres (default), ceres-dogleg, ipopt or nlopt-...")
      ->check(CLI::IsMember(solvers::least_squares_solver_names()));
  kt->add_flag("--json", args.json, "Print one JSON object");
  fit->require_subcommand(1);
  return kt;
}

CLI::App* fit_parent(CLI::App& app) { return app.get_subcommand("fit");
}

int run_fit_command(const FitArgs& args) {
  fitting::FlightLog log;
  try {
    log = fitting::read_flight_log(args.log);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const std::string axes = args.axis.empty() ? "xy" : args.axis;
  nlohmann::json out = nlohmann::json::object();
  bool ok = true;
  for (char axis : axes) {
    fitting::KThetaEstimate e;
    try {
      e = fitting::fit_k_theta(axis_data(log, axis), args.solver);
    } catch (const std::invalid_argument& err) {
      throw InputError(args.log + ": axis " + std::string(1, axis) + ": " + err.what());
    }
    ok = ok && e.success();
    const auto j = to_json(axis, e);
    if (args.json) {
      if (axes.size() == 1) out = j;
      else out[std::string(1, axis)] = j;
    } else {
      std::cout << "axis " << axis << ": k_theta = " << e.k_theta << " +- " << e.k_theta_stderr
                << " m/s^2 per rad (" << j["k_theta_per_degree"].get<double>() << " per degree), "
                << "rmse = " << e.rmse << " m, lag = " << e.lag << " s, " << e.rows << " rows, "
                << j["status"].get<std::string>();
      for (const auto& [name, flag] : j["flags"].items())
        if (flag != "none") std::cout << ", " << name << ": " << flag.get<std::string>();
      std::cout << "\n";
    }
  }
  if (args.json) {
    // No config: config_sha256 and seed are null; the flight log is the data file.
    out["provenance"] = provenance("", 0, nlohmann::json::array({data_file_record(args.log)}));
    out["provenance"]["config_sha256"] = nullptr;
    out["provenance"]["seed"] = nullptr;
    out["schema_version"] = schema_version;
    std::cout << out.dump(2) << "\n";
  }
  return ok ? 0 : 1;
}

}  // namespace mast::experiments
