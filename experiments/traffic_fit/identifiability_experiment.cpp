// Identifiability of the lane-less model: a scene simulated with known
// parameters ([road], [cones], [model], [simulation], [[vehicles]] as traffic_lane_less), the
// thesis's camera noise added (8.3.2: 2 m across, 2.4 m along the road) with a new seed per
// run, the parameters estimated with fitted initial states, and the 2-sigma intervals scored
// against the truth: Gauss-Newton (estimate +- 2 stderr), or profile-likelihood (z = 2, the
// other entries re-optimised; solvers/least_squares/uncertainty.hpp) for the parameters named in
// `profile`, whose Gauss-Newton intervals the nonlinearity of the model makes too short.
// Extra table:
//   [study]  seeds (runs), noise_x_m, noise_y_m, parameters (names), solver,
//            fit_initial_state (default true), profile (names among parameters; default none)
//   [start]  start values as in traffic_fit (omit: the truth scaled by 1.25)
#include <cmath>
#include <iomanip>
#include <sstream>

#include "mast/experiments/traffic/traffic_config.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_config.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_kinds.hpp"
#include "mast/experiments/results/progress.hpp"
#include "mast/fitting/traffic/fit_lane_less.hpp"
#include "mast/fitting/traffic/synthetic_traffic.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"

namespace mast::experiments {
namespace {

struct Study {
  traffic::TrafficConfig truth;
  problems::IdentificationSetup setup;
  fitting::SyntheticOptions noise;
  int seeds = 50;
  std::uint64_t first_seed = 1;
  std::string solver = "ceres";
  std::vector<bool> profile;  // per free parameter: profile-likelihood interval
  nlohmann::json inputs;
};

class IdentifiabilityExperiment : public Experiment {
 public:
  explicit IdentifiabilityExperiment(Study s) : s_(std::move(s)) {}
  nlohmann::json inputs() const override { return s_.inputs; }

  ExperimentResult run() const override {
    ExperimentResult result;
    const auto& free = s_.setup.free;
    const auto nf = static_cast<Eigen::Index>(free.size());
    problems::TrafficParameterValues truth_values;
    truth_values.gains = s_.truth.options.gains;
    truth_values.weight_exponent = 1;
    const Eigen::VectorXd all_truth = truth_values.as_vector();
    Eigen::VectorXd truth(nf);
    for (Eigen::Index q = 0; q < nf; ++q) truth(q) = all_truth(static_cast<int>(free[static_cast<std::size_t>(q)]));

    common::CsvTable table({"seed", "parameter", "truth", "estimate", "stderr", "lower", "upper", "interval",
                            "inside_2sigma", "status"},
                           {"parameter", "interval", "status"});
    Eigen::VectorXd inside = Eigen::VectorXd::Zero(nf), sum_err = Eigen::VectorXd::Zero(nf),
                    sum_se = Eigen::VectorXd::Zero(nf), sum_sq = Eigen::VectorXd::Zero(nf);
    int solved = 0, failed = 0;
    long evaluations = 0, profile_solves = 0;
    std::vector<std::string> profile_failures;
    fitting::LaneLessFitOptions fo;
    fo.solver = s_.solver;
    Progress progress = Progress::on_stderr(static_cast<std::size_t>(s_.seeds), "identifiability fits");
    for (int k = 0; k < s_.seeds; ++k) {
      fitting::SyntheticOptions noise = s_.noise;
      noise.seed = s_.first_seed + static_cast<std::uint64_t>(k);
      progress.step("seed " + std::to_string(noise.seed));
      const auto syn = fitting::synthetic_case(s_.truth.scene, s_.truth.tracks, s_.truth.options, noise,
                                               "seed " + std::to_string(noise.seed));
      const auto e = fitting::fit_lane_less({syn.c}, s_.setup, fo);
      evaluations += e.evaluations;
      bool ok = e.success() && e.stderrs.allFinite();
      std::vector<double> lower(static_cast<std::size_t>(nf)), upper(static_cast<std::size_t>(nf));
      for (Eigen::Index q = 0; ok && q < nf; ++q) {
        const double est = e.estimate(q), se = e.stderrs(q);
        lower[static_cast<std::size_t>(q)] = est - 2 * se, upper[static_cast<std::size_t>(q)] = est + 2 * se;
        if (!s_.profile[static_cast<std::size_t>(q)]) continue;
        solvers::ProfileOptions po;
        po.z = 2;
        po.relative_accuracy = 1e-2;  // each end to 1 % of a standard error: plenty for coverage
        // Far out along a flat profile a re-optimisation can crawl; one cut short on 50
        // iterations widens the interval over its value instead of deciding it.
        fitting::LaneLessFitOptions pfo = fo;
        pfo.solver_options.max_iterations = 50;
        const solvers::ProfileInterval pi = fitting::lane_less_profile({syn.c}, s_.setup, e, static_cast<int>(q), pfo, po);
        profile_solves += pi.solves;
        ok = ok && pi.success;
        if (!pi.success) profile_failures.push_back("seed " + std::to_string(noise.seed) + ": " + pi.message);
        lower[static_cast<std::size_t>(q)] = pi.lower, upper[static_cast<std::size_t>(q)] = pi.upper;
      }
      ok ? ++solved : ++failed;
      for (Eigen::Index q = 0; q < nf; ++q) {
        const double est = e.estimate(q), se = e.stderrs(q);
        const double lo = lower[static_cast<std::size_t>(q)], hi = upper[static_cast<std::size_t>(q)];
        const bool in = ok && lo <= truth(q) && truth(q) <= hi;
        table.add_cells({static_cast<double>(noise.seed),
                         std::string(problems::kTrafficParameterNames[static_cast<std::size_t>(free[static_cast<std::size_t>(q)])]),
                         truth(q), est, se, ok ? lo : std::nan(""), ok ? hi : std::nan(""),
                         std::string(s_.profile[static_cast<std::size_t>(q)] ? "profile" : "gauss_newton"),
                         in ? 1.0 : 0.0, std::string(ok ? "ok" : "failed")});
        if (!ok) continue;
        inside(q) += in ? 1 : 0;
        sum_err(q) += est - truth(q);
        sum_sq(q) += (est - truth(q)) * (est - truth(q));
        sum_se(q) += se;
      }
    }
    auto& out = result.outputs;
    nlohmann::json per = nlohmann::json::object();
    double all_inside = 0;
    bool bias_ok = true;
    for (Eigen::Index q = 0; q < nf; ++q) {
      const auto i = static_cast<std::size_t>(free[static_cast<std::size_t>(q)]);
      const double n = std::max(1, solved);
      const double bias = sum_err(q) / n, mean_se = sum_se(q) / n;
      all_inside += inside(q);
      bias_ok = bias_ok && std::abs(bias) < mean_se;
      per[problems::kTrafficParameterNames[i]] = {
          {"truth", truth(q)}, {"coverage_2sigma", inside(q) / n}, {"bias", bias}, {"mean_stderr", mean_se},
          {"bias_over_stderr", mean_se > 0 ? bias / mean_se : std::nan("")},
          {"rmse", std::sqrt(sum_sq(q) / n)}, {"unit", problems::kTrafficParameterUnits[i]},
          {"interval", s_.profile[static_cast<std::size_t>(q)] ? "profile" : "gauss_newton"}};
    }
    const double coverage = solved > 0 ? all_inside / (static_cast<double>(solved) * static_cast<double>(nf)) : 0.0;
    out["parameters"] = per;
    out["coverage_2sigma"] = coverage;
    out["bias_below_one_stderr"] = bias_ok;
    out["runs"] = s_.seeds;
    out["solved"] = solved;
    out["failed"] = failed;
    out["evaluations"] = evaluations;
    out["profile_solves"] = profile_solves;
    out["profile_failures"] = profile_failures;
    std::ostringstream md;
    md << "# Identifiability: " << s_.seeds << " seeds, noise " << s_.noise.noise_x << " m across, "
       << s_.noise.noise_y << " m along\n\n| parameter | interval | truth | coverage of 2 sigma | bias | mean stderr | bias / stderr | RMSE |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (auto it = per.begin(); it != per.end(); ++it) {
      const auto& j = it.value();
      char line[256];
      std::snprintf(line, sizeof line, "| %s | %s | %.4g | %.3f | %.3g | %.3g | %.3f | %.3g |\n", it.key().c_str(),
                    j["interval"].get<std::string>() == "profile" ? "profile" : "Gauss-Newton", j["truth"].get<double>(), j["coverage_2sigma"].get<double>(), j["bias"].get<double>(),
                    j["mean_stderr"].get<double>(), j["bias_over_stderr"].get<double>(), j["rmse"].get<double>());
      md << line;
    }
    md << "\nAll parameters together: " << std::fixed << std::setprecision(3) << coverage << " of the 2-sigma intervals hold the truth; "
       << solved << " of " << s_.seeds << " fits solved.\n";
    result.tables = {{"estimates.csv", table}};
    result.texts = {{"report.md", md.str()}};
    result.success = failed == 0;
    result.status = failed == 0 ? "ok" : std::to_string(failed) + " fits failed";
    return result;
  }

 private:
  Study s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  Study s;
  s.truth = traffic::read_traffic_config(root);
  const ConfigTable study = root.table("study");
  s.seeds = static_cast<int>(study.integer_or("seeds", 50, Range::between(1, 100000)));
  s.first_seed = static_cast<std::uint64_t>(study.integer_or("first_seed", 1, Range::non_negative()));
  s.noise.noise_x = study.number_or("noise_x_m", 2.0, Range::non_negative());
  s.noise.noise_y = study.number_or("noise_y_m", 2.4, Range::non_negative());
  s.solver = study.choice_or("solver", "ceres", solvers::least_squares_solver_names());
  s.setup.free = traffic_fit::read_free_parameters(study);
  s.setup.fit_initial_state = study.boolean_or("fit_initial_state", true);
  s.profile.assign(s.setup.free.size(), false);
  const std::vector<std::string> profile = study.has("profile") ? study.strings("profile") : std::vector<std::string>{};
  for (const std::string& name : profile) {
    bool found = false;
    for (std::size_t q = 0; q < s.setup.free.size(); ++q)
      if (problems::kTrafficParameterNames[static_cast<std::size_t>(s.setup.free[q])] == name) s.profile[q] = found = true;
    if (!found) study.fail("profile", "names '" + name + "', which is not among the estimated parameters");
  }
  if (s.setup.free.empty()) study.fail("parameters", "is empty: nothing to estimate");
  if (const auto start = root.optional_table("start")) {
    s.setup.fixed = traffic_fit::read_parameter_values(start);
  } else {
    s.setup.fixed.gains = s.truth.options.gains;
    Eigen::VectorXd v = s.setup.fixed.as_vector();
    for (auto p : s.setup.free) v(static_cast<int>(p)) *= 1.25;
    s.setup.fixed = problems::TrafficParameterValues::from_vector(v);
  }
  // Fixed parameters stay at the truth; only the free ones start elsewhere.
  {
    problems::TrafficParameterValues t;
    t.gains = s.truth.options.gains;
    Eigen::VectorXd v = t.as_vector();
    const Eigen::VectorXd start = s.setup.fixed.as_vector();
    for (auto p : s.setup.free) v(static_cast<int>(p)) = start(static_cast<int>(p));
    s.setup.fixed = problems::TrafficParameterValues::from_vector(v);
    s.setup.fixed.gains.vx_smoothing = s.truth.options.gains.vx_smoothing;
  }
  s.inputs = s.truth.inputs();
  std::vector<std::string> names;
  for (auto p : s.setup.free) names.push_back(problems::kTrafficParameterNames[static_cast<std::size_t>(p)]);
  s.inputs["study"] = {{"seeds", s.seeds}, {"first_seed", s.first_seed}, {"noise_x_m", s.noise.noise_x},
                       {"noise_y_m", s.noise.noise_y}, {"parameters", names}, {"solver", s.solver},
                       {"fit_initial_state", s.setup.fit_initial_state}, {"profile", profile}};
  return std::make_unique<IdentifiabilityExperiment>(std::move(s));
}

}  // namespace

ExperimentKind traffic_identifiability_kind() {
  return {"traffic_identifiability",
          "Lane-less parameters recovered from synthetic data with the thesis's "
          "camera noise over many seeds; coverage of the 2-sigma intervals and bias",
          parse, "traffic_identifiability.py"};
}

}  // namespace mast::experiments
