// Experiment 5 (thesis 6.3.2, Figs. 6.15-6.16): consensus (6.1) when positions are exchanged at
// a finite rate and held between exchanges (dynamics/consensus/sampled_consensus.hpp). Per rate:
// the spectral radius of the exact per-period map Phi(mu, h), the verdict it predicts
// (rho < 1: consensus), and an RK4 simulation of the held-position law per axis whose verdict
// is read from the disagreement alone: "converges" when it falls below converged_fraction of
// its initial value within the horizon, "fails" otherwise. The critical exchange rate of
// critical_exchange separates the two.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "mast/dynamics/consensus/sampled_consensus.hpp"
#include "mast/experiments/consensus/consensus_ch6_kinds.hpp"
#include "mast/experiments/consensus/network_config.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
namespace {

using common::fixed;

struct ExchangeSetup {
  consensus::NetworkConfig net;
  std::vector<double> rates_hz;
  double duration = 400;  // s
  int substeps = 50;
  double converged_fraction = 1e-2;
  bool has_thesis = false;  // the [thesis] table is optional: without it, no thesis column
  std::vector<double> thesis_converging_hz, thesis_failing_hz;
  double thesis_point[2] = {0, 0};
  double thesis_time = 0;
};

class ExchangeRateExperiment : public Experiment {
 public:
  explicit ExchangeRateExperiment(ExchangeSetup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    nlohmann::json j = {{"network", s_.net.inputs()},
                        {"exchange",
                         {{"rates_hz", s_.rates_hz},
                          {"duration_s", s_.duration},
                          {"rk4_substeps", s_.substeps},
                          {"converged_fraction", s_.converged_fraction}}}};
    if (s_.has_thesis) {
      j["thesis"] = {{"section", "6.3.2, Experiment 5"},
                     {"converging_rates_hz", s_.thesis_converging_hz},
                     {"failing_rates_hz", s_.thesis_failing_hz},
                     {"consensus_point_m", {s_.thesis_point[0], s_.thesis_point[1]}},
                     {"consensus_time_s", s_.thesis_time}};
    }
    return j;
  }

  ExperimentResult run() const override {
    const Eigen::MatrixXd L = dynamics::interaction_matrix(s_.net.graph(), s_.net.form);
    const double gamma = s_.net.damping;
    const auto crit = dynamics::critical_exchange(L, gamma);
    const double px = dynamics::consensus_point(L, s_.net.p0.col(0), s_.net.v0.col(0), gamma);
    const double py = dynamics::consensus_point(L, s_.net.p0.col(1), s_.net.v0.col(1), gamma);

    std::vector<std::string> columns = {"rate_hz", "period_s", "spectral_radius", "predicted_converges",
                                        "initial_disagreement_m", "final_disagreement_m",
                                        "measured_rate_per_period", "simulated_converges", "agree",
                                        "consensus_time_s"};
    if (s_.has_thesis) columns.push_back("thesis_converges");
    common::CsvTable table(columns);
    common::CsvTable traces({"rate_hz", "t_s", "disagreement_m", "max_speed_mps"});
    std::ostringstream md;
    md << "Critical data-exchange rate " << fixed(crit.rate, 4) << " Hz (period "
       << fixed(crit.period, 4) << " s, first failing mode mu = " << fixed(crit.mu, 4) << ")\n\n"
       << "| rate (Hz) | period (s) | spectral radius | predicted | simulated | agree | consensus "
          "time (s) |"
       << (s_.has_thesis ? " thesis |\n|---|---|---|---|---|---|---|---|\n" : "\n|---|---|---|---|---|---|---|\n");
    nlohmann::json rows = nlohmann::json::array();
    bool all_agree = true, converging_above = false, failing_below = false;
    for (double rate : s_.rates_hz) {
      const double h = 1.0 / rate;
      const double rho = dynamics::sampled_consensus_spectral_radius(L, gamma, h);
      const bool predicted = rho < 1;
      const int periods = std::max(2, static_cast<int>(std::ceil(s_.duration * rate)));
      const auto tx = dynamics::simulate_sampled_consensus(L, gamma, h, s_.net.p0.col(0),
                                                           s_.net.v0.col(0), periods, s_.substeps);
      const auto ty = dynamics::simulate_sampled_consensus(L, gamma, h, s_.net.p0.col(1),
                                                           s_.net.v0.col(1), periods, s_.substeps);
      const double d0 = std::max((s_.net.p0.col(0).array() - s_.net.p0.col(0).mean()).abs().maxCoeff(),
                                 (s_.net.p0.col(1).array() - s_.net.p0.col(1).mean()).abs().maxCoeff());
      traces.add_row({rate, 0.0, d0, std::max(s_.net.v0.col(0).cwiseAbs().maxCoeff(),
                                              s_.net.v0.col(1).cwiseAbs().maxCoeff())});
      std::vector<double> d(periods);
      double t_consensus = NAN;
      for (int k = 0; k < periods; ++k) {
        d[k] = std::max(tx.disagreement[k], ty.disagreement[k]);
        traces.add_row({rate, (k + 1) * h, d[k], std::max(tx.speed[k], ty.speed[k])});
      }
      // Consensus time: from then on every agent within 2.5 m of the mean on both axes (the
      // thesis's 5 m pairwise criterion of 6.3.2, taken per axis about the mean).
      for (int k = periods - 1; k >= 0 && d[k] <= 2.5; --k) t_consensus = (k + 1) * h;
      if (!(d[periods - 1] <= 2.5)) t_consensus = NAN;
      const double dN = d[periods - 1];
      const bool simulated = std::isfinite(dN) && dN <= s_.converged_fraction * d0;
      // Per-period growth of the disagreement over the second half of the run: it tends to rho.
      const int half = periods / 2;
      const double measured =
          std::pow(d[periods - 1] / d[half - 1], 1.0 / static_cast<double>(periods - half));
      const bool agree = predicted == simulated;
      all_agree = all_agree && agree;
      if (rate > crit.rate && simulated) converging_above = true;
      if (rate < crit.rate && !simulated) failing_below = true;
      const bool in_conv = std::find(s_.thesis_converging_hz.begin(), s_.thesis_converging_hz.end(),
                                     rate) != s_.thesis_converging_hz.end();
      const bool in_fail = std::find(s_.thesis_failing_hz.begin(), s_.thesis_failing_hz.end(),
                                     rate) != s_.thesis_failing_hz.end();
      const double thesis = in_conv ? 1.0 : in_fail ? 0.0 : NAN;
      std::vector<double> row = {rate, h, rho, predicted ? 1.0 : 0.0, d0, dN, measured, simulated ? 1.0 : 0.0,
                                 agree ? 1.0 : 0.0, t_consensus};
      if (s_.has_thesis) row.push_back(thesis);
      table.add_row(row);
      md << "| " << rate << " | " << fixed(h, 3) << " | " << fixed(rho, 4) << " | "
         << (predicted ? "converges" : "fails") << " | " << (simulated ? "converges" : "fails")
         << " | " << (agree ? "yes" : "NO") << " | " << fixed(t_consensus) << " |";
      if (s_.has_thesis) md << " " << (in_conv ? "converges" : in_fail ? "fails" : "-") << " |";
      md << "\n";
      nlohmann::json entry = {{"rate_hz", rate},
                      {"period_s", h},
                      {"spectral_radius", rho},
                      {"predicted", predicted ? "converges" : "fails"},
                      {"simulated", simulated ? "converges" : "fails"},
                      {"agree", agree},
                      {"initial_disagreement_m", d0},
                      {"final_disagreement_m", number_or_null(dN)},
                      {"measured_rate_per_period", number_or_null(measured)},
                      {"consensus_time_s", number_or_null(t_consensus)}};
      if (s_.has_thesis) entry["thesis"] = in_conv ? "converges" : in_fail ? "fails" : "not reported";
      rows.push_back(entry);
    }
    ExperimentResult result;
    result.tables = {{"exchange_rates.csv", table}, {"disagreement.csv", traces}};
    const nlohmann::json plot = {{"critical_rate_hz", crit.rate}};
    result.texts = {{"exchange_rates.md", md.str()}, {"plot_parameters.json", plot.dump(2) + "\n"}};
    result.outputs = {{"critical_rate_hz", crit.rate},
                      {"critical_period_s", crit.period},
                      {"critical_mode_mu", crit.mu},
                      {"predicted_consensus_point_m", {px, py}},
                      {"rates", rows},
                      {"verdicts_agree", all_agree},
                      {"converges_above_critical", converging_above},
                      {"fails_below_critical", failing_below}};
    if (s_.has_thesis) result.outputs["thesis_consensus_point_m"] = {s_.thesis_point[0], s_.thesis_point[1]};
    result.success = all_agree && converging_above && failing_below;
    result.status = result.success
                        ? "simulation converges above the critical rate and fails below it"
                        : "a simulated verdict disagrees with the spectral radius, or no rate "
                          "lies on one side of the critical rate";
    return result;
  }

 private:
  ExchangeSetup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  ExchangeSetup s;
  s.net = consensus::read_network(root.table("network"), true);
  const ConfigTable ex = root.table("exchange");
  s.rates_hz = ex.numbers("rates_hz", Range{0.0, 1e3, false, true}, 1, 100);
  for (std::size_t k = 1; k < s.rates_hz.size(); ++k)
    if (!(s.rates_hz[k] < s.rates_hz[k - 1])) ex.fail("rates_hz", "must be strictly decreasing");
  s.duration = ex.number("duration_s", Range{0.0, 1e5, false, true});
  s.substeps = static_cast<int>(ex.integer_or("rk4_substeps", 50, Range::between(1, 10000)));
  s.converged_fraction = ex.number_or("converged_fraction", 1e-2, Range{0.0, 1.0, false, false});
  for (double r : s.rates_hz) {
    if (s.duration * r < 4) ex.fail("duration_s", "must hold at least 4 exchange periods at every rate");
    if (s.duration * r * s.substeps > 2e7) ex.fail("duration_s", "gives more than 2e7 RK4 steps at some rate");
  }
  if (const auto th = root.optional_table("thesis")) {
    s.has_thesis = true;
    s.thesis_converging_hz = th->numbers("converging_rates_hz", Range::positive());
    s.thesis_failing_hz = th->numbers("failing_rates_hz", Range::positive());
    const auto pt = th->numbers("consensus_point_m", Range::any(), 2, 2);
    s.thesis_point[0] = pt[0];
    s.thesis_point[1] = pt[1];
    s.thesis_time = th->number("consensus_time_s", Range::non_negative());
  }
  return std::make_unique<ExchangeRateExperiment>(std::move(s));
}

}  // namespace

ExperimentKind consensus_exchange_rate_kind() {
  return {"consensus_exchange_rate",
          "Thesis 6.3.2, Experiment 5: consensus against the data-exchange rate, critical rate",
          parse, "consensus_exchange_rate.py"};
}

}  // namespace mast::experiments
