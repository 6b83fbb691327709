#include "mast/experiments/quadrotor/k_theta_identification_experiment.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "mast/dynamics/quadrotor/quadrotor_parameters.hpp"
#include "mast/common/text.hpp"
#include "mast/fitting/k_theta/fit_k_theta.hpp"
#include "mast/fitting/k_theta/simulated_flight_log.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"

namespace mast::experiments {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct Setup {
  fitting::SimulatedLogSpec spec;
  int seeds = 10;
  std::string solver = "ceres";
};

class KThetaIdentification : public Experiment {
 public:
  explicit KThetaIdentification(Setup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    const auto& p = s_.spec;
    nlohmann::json log = {
        {"source", p.source == fitting::LogSource::quadrotor ? "quadrotor" : "lagged_double_integrator"},
        {"sensing", p.sensing == fitting::Sensing::gps ? "gps" : "motion_capture"},
        {"duration_s", p.duration_s}, {"waypoint_range_m", p.waypoint_range_m},
        {"waypoint_dwell_s", p.waypoint_dwell_s}, {"angle_limit_deg", p.angle_limit_rad / kDegree},
        {"seeds", s_.seeds}};
    if (p.source == fitting::LogSource::quadrotor) log["vehicle"] = p.vehicle;
    else log["true_k_theta_mps2_per_rad"] = p.true_k_theta, log["true_lag_s"] = p.true_lag_s;
    return {{"log", log}, {"fit", {{"solver", s_.solver}}}};
  }

  ExperimentResult run() const override {
    common::CsvTable estimates({"seed", "axis", "k_theta_mps2_per_rad", "stderr_mps2_per_rad",
                                 "lag_s", "lag_stderr_s", "rmse_m", "true_k_theta_mps2_per_rad",
                                 "z_score", "covered_2sigma", "solved", "flags"},
                                {"axis", "flags"});
    common::CsvTable first_log({"t", "x", "y", "pitch_cmd", "roll_cmd"});
    std::ostringstream md;
    md << "| seed | axis | k_theta (m/s^2/rad) | stderr | lag (s) | RMSE (m) | z = (k - true) / stderr | flags |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    int covered = 0, fits = 0, solved = 0;
    double sum = 0, worst_rel = 0, true_k = 0, noise = 0, sum_stderr = 0, sum_rmse = 0;
    for (int seed = 1; seed <= s_.seeds; ++seed) {
      fitting::SimulatedLogSpec spec = s_.spec;
      spec.seed = static_cast<std::uint64_t>(seed);
      const auto log = fitting::simulate_flight_log(spec);
      true_k = log.true_k_theta;
      noise = log.noise_sigma_m;
      if (seed == 1)  // rows with a fix, in the schema of docs/flight_log_schema.md
        for (std::size_t i = 0; i < log.x.t.size(); ++i)
          if (!std::isnan(log.x.position[i]))
            first_log.add_row({log.x.t[i], log.x.position[i], log.y.position[i], log.x.command[i],
                               log.y.command[i]});
      for (int axis = 0; axis < 2; ++axis) {
        const auto e = fitting::fit_k_theta(axis == 0 ? log.x : log.y, s_.solver);
        const double z = e.k_theta_stderr > 0 ? (e.k_theta - true_k) / e.k_theta_stderr : NAN;
        const bool in = std::abs(e.k_theta - true_k) <= 2 * e.k_theta_stderr;
        ++fits;
        solved += e.success() ? 1 : 0;
        covered += in ? 1 : 0;
        sum += e.k_theta;
        sum_stderr += e.k_theta_stderr;
        sum_rmse += e.rmse;
        worst_rel = std::max(worst_rel, std::abs(e.k_theta / true_k - 1));
        // The parameters carrying an uncertainty flag, e.g. "lag: at_bound" (GPS cannot see the lag).
        const std::vector<std::string> flagged =
            e.uncertainty.flags.empty()  // no uncertainty after a failed solve
                ? std::vector<std::string>{}
                : e.uncertainty.flag_descriptions({"k_theta", "lag", "initial_position", "initial_velocity"});
        const std::string flags = flagged.empty() ? "none" : common::join(flagged, "; ");
        estimates.add_cells({double(seed), std::string(axis == 0 ? "x" : "y"), e.k_theta, e.k_theta_stderr, e.lag,
                             e.lag_stderr, e.rmse, true_k, z, in ? 1.0 : 0.0, e.success() ? 1.0 : 0.0, flags});
        md << "| " << seed << " | " << (axis == 0 ? "x" : "y") << " | " << e.k_theta << " | "
           << e.k_theta_stderr << " | " << e.lag << " | " << e.rmse << " | " << z << " | " << flags << " |\n";
      }
    }
    ExperimentResult result;
    result.tables = {{"estimates.csv", estimates}, {"flight_log_seed1.csv", first_log}};
    result.texts = {{"estimates.md", md.str()}};
    result.outputs = {{"fits", fits},
                      {"solved", solved},
                      {"mean_k_theta_mps2_per_rad", sum / fits},
                      {"true_k_theta_mps2_per_rad", true_k},
                      {"worst_relative_error", worst_rel},
                      {"coverage_2sigma", double(covered) / fits},
                      {"mean_stderr_mps2_per_rad", sum_stderr / fits},
                      {"mean_rmse_m", sum_rmse / fits},
                      {"sensor_noise_sigma_m", noise}};
    result.success = solved == fits;
    result.status = result.success ? "every fit solved" : "some fits failed";
    return result;
  }

 private:
  Setup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  Setup s;
  const ConfigTable log = root.table("log");
  const std::string source = log.choice("source", {"quadrotor", "lagged_double_integrator"});
  s.spec.source = source == "quadrotor" ? fitting::LogSource::quadrotor
                                        : fitting::LogSource::lagged_double_integrator;
  s.spec.sensing = log.choice("sensing", {"motion_capture", "gps"}) == "gps"
                       ? fitting::Sensing::gps
                       : fitting::Sensing::motion_capture;
  if (s.spec.source == fitting::LogSource::quadrotor) {
    s.spec.vehicle = log.choice("vehicle", dynamics::quadrotor_names());
  } else {
    s.spec.true_k_theta = log.number("true_k_theta_mps2_per_rad", Range{0.0, 1e3, false, true});
    s.spec.true_lag_s = log.number("true_lag_s", Range{0.0, 1.0, false, true});
  }
  s.spec.duration_s = log.number("duration_s", Range{0.0, 3600.0, false, true});
  s.spec.waypoint_range_m = log.number("waypoint_range_m", Range{0.0, 1e4, false, true});
  s.spec.waypoint_dwell_s = log.number("waypoint_dwell_s", Range{0.0, 600.0, false, true});
  s.spec.angle_limit_rad = log.number("angle_limit_deg", Range{0.0, 45.0, false, true}) * kDegree;
  s.seeds = static_cast<int>(log.integer_or("seeds", 10, Range::between(1, 1000)));
  if (auto fit = root.optional_table("fit")) s.solver = fit->choice_or("solver", "ceres", solvers::least_squares_solver_names());
  return std::make_unique<KThetaIdentification>(s);
}

}  // namespace

ExperimentKind k_theta_identification_kind() {
  return {"k_theta_identification",
          "k_theta by NLP from simulated flight logs, with standard errors and coverage", parse,
          "k_theta_identification.py"};
}

}  // namespace mast::experiments
