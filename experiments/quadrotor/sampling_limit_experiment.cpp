#include "mast/experiments/quadrotor/sampling_limit_experiment.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "mast/dynamics/quadrotor/quadrotor_simulation.hpp"
#include "mast/problems/consensus_tracking/sampled_tree_simulation.hpp"
#include "mast/problems/quadrotor/time_optimal_outer_loop.hpp"

namespace mast::experiments {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct Setup {
  std::string vehicle = "crazyflie_2_0";
  double k_theta = 0.1375 / kDegree;   // m/s^2 per rad, the thesis code's (errata 12, docs/errata.md)
  double angle_limit = 7 * kDegree;    // follower's beta_i as an angle
  double leader_bound = 0.0;           // beta_0, m/s^2 (a stationary leader)
  double z0 = 2.3;                     // m, Table 5.4
  std::vector<double> sampling_times;  // s
  std::vector<double> thesis_times;    // s, Table 5.4's t-bar (NaN where not measured)
  double duration = 10.0;              // s
  double handoff_radius = 0.1;         // m
  double fail_rms = 0.5;               // m: RMS deviation from the first T_s beyond this = failed
};

struct Flight {
  problems::DifferenceTrajectory z;  // x_i - x_p and its rate at every outer sample
  double handoff = -1, consensus = -1, overshoot = 0, max_tilt = 0;
};

Flight fly(const Setup& s, double ts) {
  const auto p = dynamics::quadrotor_by_name(s.vehicle);
  const dynamics::QuadrotorModel model(p);
  // With the leader at rest the law (5.5)-(5.6) is the time-optimal law of the difference with
  // the relative bound b = k_theta beta_i - beta_0, so the law's gain is b / beta_i.
  problems::TimeOptimalOuterLoopSettings set;
  set.angle_limit = s.angle_limit;
  const double b = s.k_theta * s.angle_limit - s.leader_bound;
  set.k_theta_law = {b / s.angle_limit, b / s.angle_limit};
  set.handoff_radius = s.handoff_radius;
  set.handoff_speed = 1e9;  // the thesis's hand-off is on distance only (5.6.2)
  problems::TimeOptimalOuterLoop loop(set);
  dynamics::QuadrotorLoopRates rates;
  rates.outer_hz = 1 / ts;
  rates.inner_hz = rates.outer_hz * std::max(1.0, std::round(500 * ts));
  const auto run = dynamics::simulate_quadrotor(
      model, dynamics::InnerLoopGains{}, dynamics::hover_state(s.z0, 0, 1),
      [&](double t, const dynamics::QuadrotorState& x) { return loop(t, x); }, s.duration, rates);
  Flight f;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    f.z.t.push_back(run.t[k]);
    f.z.e.push_back(run.x[k](0));
    f.z.e_rate.push_back(run.x[k](3));
    f.overshoot = std::max(f.overshoot, -run.x[k](0));
    f.max_tilt = std::max(f.max_tilt, std::abs(run.x[k](7)));
  }
  f.handoff = loop.axis_handoff_time(0);
  // Consensus time: from then on the follower stays within the hand-off radius.
  for (std::size_t k = run.t.size(); k-- > 0;)
    if (std::abs(run.x[k](0)) > s.handoff_radius) {
      f.consensus = k + 1 < run.t.size() ? run.t[k + 1] : -1;
      break;
    }
  return f;
}

class SamplingLimit : public Experiment {
 public:
  explicit SamplingLimit(Setup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    std::vector<double> ms;
    for (double t : s_.sampling_times) ms.push_back(t * 1e3);
    return {{"vehicle", {{"model", s_.vehicle}, {"k_theta_mps2_per_deg", s_.k_theta * kDegree},
                         {"angle_limit_deg", s_.angle_limit / kDegree}}},
            {"pursuit", {{"leader_bound_mps2", s_.leader_bound}, {"z0_m", s_.z0},
                         {"handoff_radius_m", s_.handoff_radius}}},
            {"sampling", {{"sampling_times_ms", ms}, {"duration_s", s_.duration},
                          {"fail_rms_m", s_.fail_rms}}}};
  }

  ExperimentResult run() const override {
    common::CsvTable table({"sampling_time_ms", "handoff_time_s", "consensus_time_s",
                             "thesis_consensus_time_s", "rms_deviation_m", "overshoot_m",
                             "max_pitch_deg", "failed"});
    common::CsvTable series({"sampling_time_ms", "t_s", "z_m"});
    std::ostringstream md;
    md << "| T_s (ms) | consensus time (s) | thesis t-bar (s) | RMS deviation from " << s_.sampling_times[0] * 1e3
       << " ms (m) | overshoot (m) | tracking |\n|---|---|---|---|---|---|\n";
    std::vector<Flight> flights;
    for (double ts : s_.sampling_times) flights.push_back(fly(s_, ts));
    double first_fail = -1;
    for (std::size_t i = 0; i < flights.size(); ++i) {
      const Flight& f = flights[i];
      const double rms = problems::rms_deviation(f.z, flights[0].z, 0.005).position;
      const bool failed = f.consensus < 0 || rms > s_.fail_rms;
      if (failed && first_fail < 0) first_fail = s_.sampling_times[i];
      const double thesis = i < s_.thesis_times.size() ? s_.thesis_times[i] : NAN;
      table.add_row({s_.sampling_times[i] * 1e3, f.handoff, f.consensus, thesis, rms, f.overshoot,
                     f.max_tilt / kDegree, failed ? 1.0 : 0.0});
      for (std::size_t k = 0; k < f.z.t.size(); ++k)
        series.add_row({s_.sampling_times[i] * 1e3, f.z.t[k], f.z.e[k]});
      md << "| " << s_.sampling_times[i] * 1e3 << " | " << f.consensus << " | "
         << (std::isnan(thesis) ? std::string("-") : std::to_string(thesis).substr(0, 4)) << " | " << rms
         << " | " << f.overshoot << " | " << (failed ? "fails" : "tracks") << " |\n";
    }
    ExperimentResult result;
    result.tables = {{"sampling_limit.csv", table}, {"difference_trajectories.csv", series}};
    result.texts = {{"sampling_limit.md", md.str()}};
    result.outputs = {{"first_failing_sampling_time_ms",
                       first_fail < 0 ? nlohmann::json(nullptr) : nlohmann::json(first_fail * 1e3)}};
    return result;
  }

 private:
  Setup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  Setup s;
  const ConfigTable v = root.table("vehicle");
  s.vehicle = v.choice("model", dynamics::quadrotor_names());
  s.k_theta = v.number("k_theta_mps2_per_deg", Range{0.0, 10.0, false, true}) / kDegree;
  s.angle_limit = v.number("angle_limit_deg", Range{0.0, 45.0, false, true}) * kDegree;
  const ConfigTable p = root.table("pursuit");
  s.leader_bound = p.number_or("leader_bound_mps2", 0.0, Range::non_negative());
  if (!(s.leader_bound < s.k_theta * s.angle_limit))
    p.fail("leader_bound_mps2", "must be below the follower's bound k_theta * angle_limit = " +
                                    std::to_string(s.k_theta * s.angle_limit) + " m/s^2 (beta_i > beta_p)");
  s.z0 = p.number("z0_m", Range{0.0, 100.0, false, true});
  s.handoff_radius = p.number_or("handoff_radius_m", 0.1, Range{0.0, 10.0, false, true});
  const ConfigTable t = root.table("sampling");
  for (double ms : t.numbers("sampling_times_ms", Range{0.0, 1000.0, false, true}, 1, 50))
    s.sampling_times.push_back(ms * 1e-3);
  if (t.has("thesis_consensus_time_s"))
    s.thesis_times = t.numbers("thesis_consensus_time_s", Range::non_negative(), 0, 50);
  s.duration = t.number_or("duration_s", 10.0, Range{0.0, 600.0, false, true});
  s.fail_rms = t.number_or("fail_rms_m", 0.5, Range{0.0, 100.0, false, true});
  return std::make_unique<SamplingLimit>(s);
}

}  // namespace

ExperimentKind quadrotor_sampling_limit_kind() {
  return {"quadrotor_sampling_limit",
          "Thesis 5.6.5 on the quadrotor: the sampling time at which pursuit tracking fails",
          parse, "quadrotor_sampling_limit.py"};
}

}  // namespace mast::experiments
