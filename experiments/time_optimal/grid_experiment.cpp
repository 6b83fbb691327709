#include "mast/experiments/time_optimal/grid_experiment.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "mast/problems/time_optimal/feedback_simulation.hpp"
#include "mast/problems/time_optimal/sampled_feedback_simulation.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"

namespace mast::experiments {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

/// Fig. 3.4's ring order, read off the tuning procedure: A1 and A5 lie on the Y axis (they tune
/// k_theta,y: from A1 the first input is -beta), A3 and A7 on the X axis, the even points on the
/// diagonals; ring k sits k grid units from the origin.
constexpr std::array<std::array<int, 2>, 8> kRingDirections = {
    {{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}}};

struct GridSetup {
  double spacing_m = 1.0;
  int rings = 2;
  std::array<double, 2> k_theta_plant{};  // m/s^2 per rad, per axis
  std::array<double, 2> k_theta_law{};
  double pitch_limit_rad = 0;
  double control_rate_hz = 0;  // 0: continuous-time law with exact switching
  problems::FeedbackSimulationOptions sim;
  problems::SampledFeedbackOptions sampled;

  std::array<double, 2> accel(const std::array<double, 2>& k) const {
    return {k[0] * pitch_limit_rad, k[1] * pitch_limit_rad};
  }
};

std::string point_name(int ring, int index) {
  static const char* letters = "ABCD";
  return std::string(1, letters[ring - 1]) + std::to_string(index);
}

class GridExperiment : public Experiment {
 public:
  explicit GridExperiment(GridSetup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    const auto a_plant = s_.accel(s_.k_theta_plant), a_law = s_.accel(s_.k_theta_law);
    return {{"grid", {{"spacing_m", s_.spacing_m}, {"rings", s_.rings}}},
            {"plant", {{"k_theta_mps2_per_deg", {s_.k_theta_plant[0] * kDegree, s_.k_theta_plant[1] * kDegree}},
                       {"pitch_limit_deg", s_.pitch_limit_rad / kDegree},
                       {"accel_max_mps2", {a_plant[0], a_plant[1]}}}},
            {"law", {{"k_theta_mps2_per_deg", {s_.k_theta_law[0] * kDegree, s_.k_theta_law[1] * kDegree}},
                     {"accel_max_mps2", {a_law[0], a_law[1]}}}},
            {"simulation", {{"control_rate_hz", s_.control_rate_hz},
                            {"sample_interval_s", s_.sim.sample_interval},
                            {"t_max_s", s_.sim.t_max},
                            {"max_switches", s_.sim.max_switches},
                            {"position_tolerance_m", s_.sim.position_tolerance},
                            {"velocity_tolerance_mps", s_.sim.velocity_tolerance}}}};
  }

  ExperimentResult run() const override {
    const auto a_plant = s_.accel(s_.k_theta_plant), a_law = s_.accel(s_.k_theta_law);
    common::CsvTable grid({"ring", "index", "x0_m", "y0_m", "switches_x", "switches_y", "time_x_s",
                            "time_y_s", "time_s", "closed_form_time_s", "final_error_m", "reached"});
    common::CsvTable traj({"ring", "index", "t_s", "x_m", "vx_mps", "ux_mps2", "y_m", "vy_mps", "uy_mps2"});
    ExperimentResult result;
    nlohmann::json points = nlohmann::json::array();
    std::ostringstream md;
    md << "| point | start (m) | switches x | switches y | time (s) | closed form (s) | ending |\n"
       << "|---|---|---|---|---|---|---|\n";
    double max_speed = 0;
    bool all_reached = true, all_one_switch = true;
    for (int ring = 1; ring <= s_.rings; ++ring) {
      for (int i = 0; i < 8; ++i) {
        const double x0 = ring * s_.spacing_m * kRingDirections[i][0];
        const double y0 = ring * s_.spacing_m * kRingDirections[i][1];
        std::array<problems::AxisTransfer, 2> axes;
        for (int k = 0; k < 2; ++k) {
          axes[k].x0 = k == 0 ? x0 : y0;
          axes[k].a_law = a_law[k];
          axes[k].a_plant = a_plant[k];
        }
        const auto runs = simulate(axes);
        double closed_form = 0;
        for (int k = 0; k < 2; ++k) {
          closed_form = std::max(
              closed_form, solvers::time_optimal_transfer(axes[k].x0, 0, 0, 0, a_plant[k]).duration);
        }
        const auto& rx = runs[0];
        const auto& ry = runs[1];
        const double time = std::max(rx.final_time, ry.final_time);
        const double error = std::hypot(rx.position_error, ry.position_error);
        const bool reached = ended_well(rx) && ended_well(ry);
        all_reached = all_reached && reached;
        // A start on an axis moves only along it: 0 switches there, at most 1 on the other axis.
        all_one_switch = all_one_switch && rx.switch_count <= 1 && ry.switch_count <= 1;
        grid.add_row({double(ring), double(i + 1), x0, y0, double(rx.switch_count),
                      double(ry.switch_count), rx.final_time, ry.final_time, time, closed_form,
                      error, reached ? 1.0 : 0.0});
        const std::size_t n = std::min(rx.t.size(), ry.t.size());
        for (std::size_t j = 0; j < n; ++j) {
          traj.add_row({double(ring), double(i + 1), rx.t[j], rx.x[j], rx.v[j], rx.u[j], ry.x[j],
                        ry.v[j], ry.u[j]});
          max_speed = std::max({max_speed, std::abs(rx.v[j]), std::abs(ry.v[j])});
        }
        const std::string name = point_name(ring, i + 1);
        points.push_back({{"point", name}, {"start_m", {x0, y0}},
                          {"switches", {rx.switch_count, ry.switch_count}},
                          {"time_s", time}, {"closed_form_time_s", closed_form},
                          {"final_error_m", error},
                          {"ending", {problems::to_string(rx.ending), problems::to_string(ry.ending)}}});
        md << "| " << name << " | (" << x0 << ", " << y0 << ") | " << rx.switch_count << " | "
           << ry.switch_count << " | " << time << " | " << closed_form << " | "
           << problems::to_string(rx.ending) << " / " << problems::to_string(ry.ending) << " |\n";
      }
    }
    common::CsvTable curve({"v_mps", "x_law_m", "x_plant_m", "y_law_m", "y_plant_m"});
    const double vmax = 1.1 * std::max(max_speed, 1e-3);
    for (int j = 0; j <= 200; ++j) {
      const double v = -vmax + 2 * vmax * j / 200.0;
      // Points of the curve s = 0 of (3.19): x = -v|v| / (2a).
      curve.add_row({v, -v * std::abs(v) / (2 * a_law[0]), -v * std::abs(v) / (2 * a_plant[0]),
                     -v * std::abs(v) / (2 * a_law[1]), -v * std::abs(v) / (2 * a_plant[1])});
    }
    result.tables = {{"grid.csv", grid}, {"trajectories.csv", traj}, {"switching_curve.csv", curve}};
    result.texts = {{"grid.md", md.str()}};
    result.outputs = {{"points", points},
                      {"all_reached", all_reached},
                      {"all_at_most_one_switch_per_axis", all_one_switch}};
    result.success = all_reached;
    result.status = all_reached ? "every start reached the origin" : "some starts did not reach the origin";
    return result;
  }

 private:
  static bool ended_well(const problems::FeedbackTrajectory& r) {
    return r.ending == problems::FeedbackEnding::reached_target ||
           r.ending == problems::FeedbackEnding::within_tolerance;
  }

  std::array<problems::FeedbackTrajectory, 2> simulate(
      const std::array<problems::AxisTransfer, 2>& axes) const {
    if (s_.control_rate_hz > 0) {
      return problems::simulate_sampled_time_optimal_feedback<2>(axes, s_.sampled);
    }
    return problems::simulate_time_optimal_feedback_per_axis(axes, s_.sim).axis;
  }

  GridSetup s_;
};

std::array<double, 2> per_axis(const std::vector<double>& v) { return {v[0], v[v.size() > 1 ? 1 : 0]}; }

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  GridSetup s;
  const ConfigTable grid = root.table("grid");
  s.spacing_m = grid.number("spacing_m", Range::positive());
  s.rings = static_cast<int>(grid.integer_or("rings", 2, Range::between(1, 4)));

  const ConfigTable plant = root.table("plant");
  const Range gain{0.0, 10.0, false, true};  // m/s^2 per degree; 10 is ~57 g per radian
  auto kp = per_axis(plant.numbers("k_theta_mps2_per_deg", gain, 1, 2));
  s.pitch_limit_rad = plant.number("pitch_limit_deg", Range{0.0, 45.0, false, true}) * kDegree;
  std::array<double, 2> kl = kp;
  if (auto law = root.optional_table("law")) kl = per_axis(law->numbers("k_theta_mps2_per_deg", gain, 1, 2));
  for (int k = 0; k < 2; ++k) {
    s.k_theta_plant[k] = kp[k] / kDegree;
    s.k_theta_law[k] = kl[k] / kDegree;
  }

  s.sim.t_max = 60.0;  // the documented defaults, also when [simulation] is absent
  s.sim.max_switches = 50;
  if (auto sim = root.optional_table("simulation")) {
    s.control_rate_hz = sim->number_or("control_rate_hz", 0.0, Range::between(0.0, 1e5));
    s.sim.sample_interval = sim->number_or("sample_interval_s", 0.01, Range{0.0, 10.0, false, true});
    s.sim.t_max = sim->number_or("t_max_s", 60.0, Range{0.0, 1e6, false, true});
    s.sim.max_switches = static_cast<int>(sim->integer_or("max_switches", 50, Range::between(1, 1e6)));
    s.sim.position_tolerance = sim->number_or("position_tolerance_m", 1e-6, Range::non_negative());
    s.sim.velocity_tolerance = sim->number_or("velocity_tolerance_mps", 1e-6, Range::non_negative());
    if (s.control_rate_hz > 0 && sim->has("sample_interval_s")) {
      sim->fail("sample_interval_s", "is not used when control_rate_hz > 0 (samples are the control "
                                     "instants); remove it");
    }
    // Each start stores t_max / interval samples per axis; refuse what cannot fit in memory.
    const double interval = s.control_rate_hz > 0 ? 1.0 / s.control_rate_hz : s.sim.sample_interval;
    constexpr double kMaxSamples = 1e7;
    if (s.sim.t_max / interval > kMaxSamples) {
      sim->fail("t_max_s", "gives " + std::to_string(s.sim.t_max / interval) +
                               " samples per start at the chosen rate; the limit is 1e7");
    }
  }
  if (s.control_rate_hz > 0) {
    s.sampled.control_period = 1.0 / s.control_rate_hz;
    s.sampled.t_max = s.sim.t_max;
    s.sampled.max_switches = s.sim.max_switches;
    s.sampled.position_tolerance = std::max(s.sim.position_tolerance, 1e-9);
    s.sampled.velocity_tolerance = std::max(s.sim.velocity_tolerance, 1e-9);
  }
  return std::make_unique<GridExperiment>(s);
}

}  // namespace

ExperimentKind time_optimal_grid_kind() {
  return {"time_optimal_grid",
          "Thesis Fig. 3.4: time-optimal feedback (3.19)-(3.20) from A1..A8, B1..B8 to the origin",
          parse, "time_optimal_grid.py"};
}

}  // namespace mast::experiments
