#pragma once
// `mast mintime`: the time-optimal transfer of one double-integrator axis, by the closed form or
// by collocation, printed as text or as one JSON object.
#include <CLI/CLI.hpp>
#include <string>

namespace mast::experiments {

struct MintimeArgs {
  std::string from, to;  // "X,V" in m and m/s
  double umax = 0;       // m/s^2
  std::string method = "closed-form";
  int nodes = 101;
  std::string scheme = "hermite-simpson";
  std::string solver = "ipopt";
  bool json = false;
};

CLI::App* add_mintime_command(CLI::App& app, MintimeArgs& args);
/// Returns the exit code: 0 solved, 1 the solver failed, 2 bad arguments.
int run_mintime_command(const MintimeArgs& args);

}  // namespace mast::experiments
