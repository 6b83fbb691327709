#include "mast/experiments/cli/mintime_command.hpp"

#include <charconv>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mast/experiments/config/config_error.hpp"
#include "mast/problems/time_optimal/double_integrator_collocation.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::experiments {
namespace {

double parse_number(const std::string& flag, const std::string& whole, const std::string& text) {
  double v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size() ||
      !std::isfinite(v)) {
    throw InputError(flag + " " + whole + ": '" + text + "' is not a finite number");
  }
  return v;
}

/// "X,V" -> (X, V); the message names the flag and the value.
std::pair<double, double> parse_state(const std::string& flag, const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
    throw InputError(flag + " " + text + ": expected POSITION,VELOCITY (m, m/s), e.g. -1,0");
  }
  return {parse_number(flag, text, text.substr(0, comma)),
          parse_number(flag, text, text.substr(comma + 1))};
}

}  // namespace

CLI::App* add_mintime_command(CLI::App& app, MintimeArgs& args) {
  auto* cmd = app.add_subcommand(
      "mintime", "Minimum-time transfer of a double integrator x''=u, |u|<=umax (thesis (3.18)-(3.20))");
  cmd->add_option("--from", args.from, "Start state X0,V0 (m, m/s)")->required();
  cmd->add_option("--to", args.to, "Target state XF,VF (m, m/s)")->required();
  cmd->add_option("--umax", args.umax, "Acceleration bound (m/s^2), > 0")->required();
  cmd->add_option("--method", args.method, "closed-form or collocation")
      ->check(CLI::IsMember({"closed-form", "collocation"}));
  cmd->add_option("--nodes", args.nodes, "Collocation nodes (>= 3)");
  cmd->add_option("--scheme", args.scheme, "Collocation scheme")
      ->check(CLI::IsMember({"trapezoidal", "hermite-simpson"}));
  cmd->add_option("--solver", args.solver, "NLP back-end for collocation (ipopt, nlopt-slsqp, ...)")
      ->check(CLI::IsMember(solvers::solver_names()));
  cmd->add_flag("--json", args.json, "Print one JSON object");
  return cmd;
}

int run_mintime_command(const MintimeArgs& args) {
  const auto [x0, v0] = parse_state("--from", args.from);
  const auto [xf, vf] = parse_state("--to", args.to);
  if (!(args.umax > 0) || !std::isfinite(args.umax)) {
    std::ostringstream v;
    v << args.umax;
    throw InputError("--umax " + v.str() + ": must be finite and > 0 (m/s^2)");
  }
  if (args.nodes < 3) throw InputError("--nodes " + std::to_string(args.nodes) + ": must be >= 3");

  nlohmann::json out = {{"method", args.method},
                        {"from", {{"position_m", x0}, {"velocity_mps", v0}}},
                        {"to", {{"position_m", xf}, {"velocity_mps", vf}}},
                        {"umax_mps2", args.umax}};
  int code = 0;
  if (args.method == "closed-form") {
    const auto p = solvers::time_optimal_transfer(x0, v0, xf, vf, args.umax);
    out["duration"] = p.duration;
    out["switch_time"] = p.switch_time;
    out["u_first"] = p.first_sign;
    out["first_arc_s"] = p.first_arc;
    out["second_arc_s"] = p.second_arc;
    out["peak_velocity_mps"] = p.peak_velocity;
  } else {
    problems::CollocationGrid grid{args.nodes, args.scheme == "trapezoidal"
                                                   ? problems::CollocationScheme::trapezoidal
                                                   : problems::CollocationScheme::hermite_simpson};
    const auto r = problems::min_time_by_collocation(x0, v0, xf, vf, args.umax, grid, args.solver);
    out["duration"] = r.duration;
    out["switch_time"] = r.switch_time;
    out["u_first"] = r.u_first;
    out["nodes"] = args.nodes;
    out["scheme"] = args.scheme;
    out["solver"] = r.result.solver;
    out["solver_status"] = std::string(solvers::to_string(r.result.status));
    out["solver_code"] = r.result.solver_code;
    out["solver_message"] = r.result.solver_message;
    out["iterations"] = r.result.iterations;
    out["max_violation"] = r.result.max_violation;
    out["wall_time_s"] = r.result.wall_time_s;
    if (!r.result.success()) code = 1;
  }
  if (args.json) {
    std::cout << out.dump() << "\n";
  } else {
    std::cout << "duration     " << out["duration"].get<double>() << " s\n"
              << "switch_time  " << out["switch_time"].get<double>() << " s\n"
              << "u_first      " << out["u_first"].get<int>() << " (times umax)\n"
              << "method       " << args.method << "\n";
    if (out.contains("solver_status")) {
      std::cout << "solver       " << out["solver"].get<std::string>() << ": "
                << out["solver_status"].get<std::string>() << "\n";
    }
  }
  if (code) std::cerr << "mast: collocation failed: " << out["solver_status"].get<std::string>() << "\n";
  return code;
}

}  // namespace mast::experiments
