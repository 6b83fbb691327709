#include "mast/experiments/quadrotor/k_theta_tuning_experiment.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "mast/fitting/k_theta/fit_k_theta.hpp"
#include "mast/fitting/k_theta/simulated_flight_log.hpp"
#include "mast/problems/quadrotor/k_theta_tuning.hpp"

namespace mast::experiments {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct Setup {
  std::string vehicle = "crazyflie_2_0";
  double angle_limit = 7 * kDegree;
  std::vector<double> initial_errors = {-0.5, 1.0};  // relative to g tan(beta) / beta
  double spacing = 1.0;
  int rings = 2;
  std::vector<double> error_sweep;                    // relative errors for the wrong-gain study
  std::uint64_t log_seed = 1;
};

class TuningExperiment : public Experiment {
 public:
  explicit TuningExperiment(Setup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    return {{"vehicle", {{"model", s_.vehicle}, {"angle_limit_deg", s_.angle_limit / kDegree}}},
            {"tuning", {{"initial_errors", s_.initial_errors}, {"spacing_m", s_.spacing}, {"rings", s_.rings}}},
            {"wrong_gain", {{"relative_errors", s_.error_sweep}}},
            {"nlp", {{"log_seed", s_.log_seed}}}};
  }

  ExperimentResult run() const override {
    const auto p = dynamics::quadrotor_by_name(s_.vehicle);
    const double k_ref = p.gravity * std::tan(s_.angle_limit) / s_.angle_limit;
    common::CsvTable history({"start_error", "axis", "trial", "k_theta_mps2_per_rad", "switches", "verdict"});
    common::CsvTable verification({"start_error", "point", "x0_m", "y0_m", "switches_x", "switches_y", "reached"});
    common::CsvTable wrong({"relative_error", "k_theta_mps2_per_rad", "switches_x", "overshoot_m", "reached"});
    std::ostringstream md;
    md << "| start error | axis | tuned k_theta (m/s^2/rad) | one-switch interval | trials | NLP estimate +- 2 sigma |\n"
       << "|---|---|---|---|---|---|\n";
    // The NLP side: a motion-capture log of the identification manoeuvre (small angles, where
    // the fit's intervals are honest; docs/quadrotor.md).
    fitting::SimulatedLogSpec log_spec = fitting::identification_manoeuvre(fitting::Sensing::motion_capture, s_.vehicle);
    log_spec.seed = s_.log_seed;
    const auto log = fitting::simulate_flight_log(log_spec);
    const fitting::KThetaEstimate nlp[2] = {fitting::fit_k_theta(log.x), fitting::fit_k_theta(log.y)};
    bool all_ok = true, agree = true;
    nlohmann::json tunings = nlohmann::json::array();
    for (double err : s_.initial_errors) {
      problems::KThetaTuningSpec spec;
      spec.vehicle = p;
      spec.angle_limit = s_.angle_limit;
      spec.initial_k_theta = {(1 + err) * k_ref, (1 + err) * k_ref};
      spec.spacing = s_.spacing;
      spec.rings = s_.rings;
      const auto r = problems::tune_k_theta(spec);
      all_ok = all_ok && r.all_one_switch;
      int trial = 0;
      for (const auto& h : r.history)
        history.add_row({err, double(h.axis), double(trial++), h.k_theta, double(h.switches),
                         double(static_cast<int>(h.verdict))});
      for (const auto& v : r.verification)
        verification.add_row({err, double(&v - &r.verification[0]), v.x0, v.y0, double(v.switches[0]),
                              double(v.switches[1]), v.reached ? 1.0 : 0.0});
      for (int a = 0; a < 2; ++a) {
        const bool overlap = r.one_switch_low[a] <= nlp[a].k_theta + 2 * nlp[a].k_theta_stderr &&
                             r.one_switch_high[a] >= nlp[a].k_theta - 2 * nlp[a].k_theta_stderr;
        agree = agree && overlap;
        md << "| " << err * 100 << " % | " << (a == 0 ? "x" : "y") << " | " << r.k_theta[a] << " | ["
           << r.one_switch_low[a] << ", " << r.one_switch_high[a] << "] | " << r.trials[a] << " | "
           << nlp[a].k_theta << " +- " << 2 * nlp[a].k_theta_stderr << " |\n";
      }
      tunings.push_back({{"start_error", err},
                         {"k_theta_mps2_per_rad", {r.k_theta[0], r.k_theta[1]}},
                         {"one_switch_interval_x", {r.one_switch_low[0], r.one_switch_high[0]}},
                         {"one_switch_interval_y", {r.one_switch_low[1], r.one_switch_high[1]}},
                         {"trials", {r.trials[0], r.trials[1]}},
                         {"all_starts_one_switch", r.all_one_switch}});
    }
    for (double err : s_.error_sweep) {
      problems::KThetaTuningSpec spec;
      spec.vehicle = p;
      spec.angle_limit = s_.angle_limit;
      const double k = (1 + err) * k_ref;
      const auto f = problems::fly_time_optimal(spec, {k, k}, -2 * s_.spacing, 0);
      wrong.add_row({err, k, double(f.switches[0]), f.overshoot[0], f.reached ? 1.0 : 0.0});
    }
    ExperimentResult result;
    result.tables = {{"tuning_history.csv", history}, {"verification.csv", verification},
                     {"wrong_gain.csv", wrong}};
    result.texts = {{"tuning.md", md.str()}};
    result.outputs = {{"reference_k_theta_mps2_per_rad", k_ref},
                      {"tunings", tunings},
                      {"nlp_k_theta_mps2_per_rad", {nlp[0].k_theta, nlp[1].k_theta}},
                      {"nlp_stderr_mps2_per_rad", {nlp[0].k_theta_stderr, nlp[1].k_theta_stderr}},
                      {"tuning_agrees_with_nlp", agree}};
    result.success = all_ok;
    result.status = all_ok ? "one switch from every start" : "some starts need more than one switch";
    return result;
  }

 private:
  Setup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  Setup s;
  const ConfigTable v = root.table("vehicle");
  s.vehicle = v.choice("model", dynamics::quadrotor_names());
  s.angle_limit = v.number("angle_limit_deg", Range{0.0, 45.0, false, true}) * kDegree;
  const ConfigTable t = root.table("tuning");
  s.initial_errors = t.numbers("initial_errors", Range{-0.9, 10.0, false, true}, 1, 10);
  s.spacing = t.number_or("spacing_m", 1.0, Range{0.0, 100.0, false, true});
  s.rings = static_cast<int>(t.integer_or("rings", 2, Range::between(1, 4)));
  if (auto w = root.optional_table("wrong_gain"))
    s.error_sweep = w->numbers("relative_errors", Range{-0.9, 10.0, false, true}, 0, 100);
  if (auto n = root.optional_table("nlp"))
    s.log_seed = static_cast<std::uint64_t>(n->integer_or("log_seed", 1, Range::between(0, 1e9)));
  return std::make_unique<TuningExperiment>(s);
}

}  // namespace

ExperimentKind k_theta_tuning_kind() {
  return {"k_theta_tuning",
          "Fig. 3.4 tuning automated on the quadrotor, wrong-gain study, NLP comparison", parse,
          "k_theta_tuning.py"};
}

}  // namespace mast::experiments
