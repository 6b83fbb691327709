#include "mast/experiments/quadrotor/approximation_experiment.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "mast/dynamics/quadrotor/quadrotor_simulation.hpp"
#include "mast/problems/quadrotor/time_optimal_outer_loop.hpp"

namespace mast::experiments {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

double degrees(double rad) { return std::round(rad / kDegree * 1e9) / 1e9; }  // as configured

struct Setup {
  std::string vehicle = "crazyflie_2_0";
  double distance = 2.0;               // m, start at (-distance, 0)
  std::vector<double> angle_limits;    // rad
  double duration = 8.0;               // s
  double break_fraction = 0.05;        // the approximation "breaks" when max |dx| > this * distance
  dynamics::QuadrotorLoopRates rates;
};

struct Comparison {
  double max_abs = 0, rms = 0, final_abs = 0;
};

class ApproximationExperiment : public Experiment {
 public:
  explicit ApproximationExperiment(Setup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    std::vector<double> deg;
    for (double b : s_.angle_limits) deg.push_back(degrees(b));
    return {{"vehicle", {{"model", s_.vehicle}}},
            {"manoeuvre", {{"distance_m", s_.distance}, {"angle_limits_deg", deg},
                           {"duration_s", s_.duration}, {"break_fraction", s_.break_fraction}}},
            {"loops", {{"outer_hz", s_.rates.outer_hz}, {"inner_hz", s_.rates.inner_hz},
                       {"plant_substeps", s_.rates.plant_substeps}}}};
  }

  ExperimentResult run() const override {
    const auto params = dynamics::quadrotor_by_name(s_.vehicle);
    const dynamics::QuadrotorModel model(params);
    const double k_eff = params.gravity;  // m/s^2 per rad, first order
    common::CsvTable series({"manoeuvre", "angle_limit_deg", "t_s", "x_quadrotor_m",
                              "x_double_integrator_m", "difference_m", "pitch_cmd_rad", "pitch_rad",
                              "altitude_m"});
    common::CsvTable summary({"manoeuvre", "angle_limit_deg", "max_abs_difference_m",
                               "rms_difference_m", "final_abs_difference_m",
                               "max_difference_over_distance", "max_altitude_drop_m"});
    std::ostringstream md;
    md << "| manoeuvre | beta (deg) | max \\|dx\\| (m) | RMS dx (m) | max \\|dx\\| / distance | max altitude drop (m) |\n"
       << "|---|---|---|---|---|---|\n";
    nlohmann::json breaks = nlohmann::json::object();
    for (int manoeuvre = 0; manoeuvre < 2; ++manoeuvre) {
      const char* name = manoeuvre == 0 ? "pd" : "time_optimal";
      double first_break = -1;
      for (double beta : s_.angle_limits) {
        dynamics::OuterLoop outer;
        problems::TimeOptimalOuterLoopSettings to;
        to.angle_limit = beta;
        // The law's gain: the steady acceleration at full tilt, g tan(beta), per beta.
        to.k_theta_law = {params.gravity * std::tan(beta) / beta, params.gravity * std::tan(beta) / beta};
        to.altitude = 1;
        auto loop = std::make_shared<problems::TimeOptimalOuterLoop>(to);
        dynamics::PositionPdGains pd;
        pd.angle_limit = beta;
        if (manoeuvre == 0) {
          outer = [pd, g = params.gravity](double, const dynamics::QuadrotorState& x) {
            return dynamics::position_pd(pd, x, 0, 0, 1, g);
          };
        } else {
          outer = [loop](double t, const dynamics::QuadrotorState& x) { return (*loop)(t, x); };
        }
        const auto run = dynamics::simulate_quadrotor(model, dynamics::InnerLoopGains{},
                                                      dynamics::hover_state(-s_.distance, 0, 1),
                                                      outer, s_.duration, s_.rates);
        // The double integrator, fed the same held pitch commands, exactly (constant input per
        // outer period).
        double x = -s_.distance, v = 0, sum2 = 0, max_drop = 0;
        Comparison c;
        for (std::size_t k = 0; k < run.t.size(); ++k) {
          const double d = run.x[k](0) - x;
          c.max_abs = std::max(c.max_abs, std::abs(d));
          sum2 += d * d;
          max_drop = std::max(max_drop, 1 - run.x[k](2));
          series.add_row({double(manoeuvre), degrees(beta), run.t[k], run.x[k](0), x, d,
                          run.command[k].pitch, run.x[k](7), run.x[k](2)});
          if (k + 1 < run.t.size()) {
            const double h = run.t[k + 1] - run.t[k], a = k_eff * run.command[k].pitch;
            x += v * h + 0.5 * a * h * h;
            v += a * h;
          }
        }
        c.rms = std::sqrt(sum2 / run.t.size());
        c.final_abs = std::abs(run.x.back()(0) - x);
        const double rel = c.max_abs / s_.distance;
        if (first_break < 0 && rel > s_.break_fraction) first_break = degrees(beta);
        summary.add_row({double(manoeuvre), degrees(beta), c.max_abs, c.rms, c.final_abs, rel, max_drop});
        md << "| " << name << " | " << degrees(beta) << " | " << c.max_abs << " | " << c.rms << " | "
           << rel << " | " << max_drop << " |\n";
      }
      breaks[name] = first_break < 0 ? nlohmann::json(nullptr) : nlohmann::json(first_break);
    }
    ExperimentResult result;
    result.tables = {{"approximation.csv", series}, {"approximation_summary.csv", summary}};
    result.texts = {{"approximation.md", md.str()}};
    result.outputs = {{"effective_gain_mps2_per_rad", k_eff},
                      {"first_angle_limit_that_breaks_deg", breaks},
                      {"break_threshold_m", s_.break_fraction * s_.distance}};
    return result;
  }

 private:
  Setup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  Setup s;
  const ConfigTable vehicle = root.table("vehicle");
  s.vehicle = vehicle.choice("model", dynamics::quadrotor_names());
  const ConfigTable m = root.table("manoeuvre");
  s.distance = m.number("distance_m", Range{0.0, 100.0, false, true});
  for (double deg : m.numbers("angle_limits_deg", Range{0.0, 45.0, false, true}, 1, 20))
    s.angle_limits.push_back(deg * kDegree);
  s.duration = m.number_or("duration_s", 8.0, Range{0.0, 120.0, false, true});
  s.break_fraction = m.number_or("break_fraction", 0.05, Range{0.0, 1.0, false, true});
  if (auto loops = root.optional_table("loops")) {
    s.rates.outer_hz = loops->number_or("outer_hz", 100, Range{0.0, 1e4, false, true});
    s.rates.inner_hz = loops->number_or("inner_hz", 500, Range{0.0, 1e5, false, true});
    s.rates.plant_substeps = static_cast<int>(loops->integer_or("plant_substeps", 4, Range::between(1, 100)));
    const double ratio = s.rates.inner_hz / s.rates.outer_hz;
    if (std::abs(ratio - std::round(ratio)) > 1e-9)
      loops->fail("inner_hz", "must be a whole multiple of outer_hz = " + std::to_string(s.rates.outer_hz));
  }
  return std::make_unique<ApproximationExperiment>(s);
}

}  // namespace

ExperimentKind quadrotor_approximation_kind() {
  return {"quadrotor_approximation",
          "Thesis 3.3.2 measured: quadrotor vs double integrator under the same commands",
          parse, "quadrotor_approximation.py"};
}

}  // namespace mast::experiments
