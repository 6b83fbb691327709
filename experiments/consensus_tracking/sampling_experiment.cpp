// Experiment 3 (thesis 5.6.5, Table 5.4, Figs. 5.10-5.11): the leader-follower pair of
// Experiment 1 under the sampled law (5.3) for a list of sampling rates, from the thesis's
// 200..50 Hz (T_s = 5..20 ms) on to rates at which tracking fails. Per rate: the consensus time,
// its deviation from the mean over the thesis's rates, and the RMS deviation of the difference
// trajectory (e, e') from the reference rate's (5 ms) on a common 1 ms grid.
// A rate "tracks" when the follower reaches the hand-off region, reaches consensus within
// duration_s and, when communication_radius_m is given, never leaves range.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "mast/experiments/consensus_tracking/consensus_config.hpp"
#include "mast/experiments/consensus_tracking/consensus_kinds.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
using common::fixed;
namespace {

using namespace consensus_tracking;

struct SweepSetup {
  PairConfig pair;
  std::vector<double> rates_hz;
  double reference_rate_hz = 200;
  double rms_grid_step = 1e-3;  // s
  // Table 5.4, thesis 5.6.5: T_s (ms), z_i(0) (m), zdot_i(0) (m/s), t_bar (s); RMS from the text.
  // The [thesis] table is optional: without it these stay empty and no thesis column is written.
  bool has_thesis = false;
  std::vector<double> thesis_period_ms, thesis_z0, thesis_zdot0, thesis_time;
  std::vector<double> thesis_rms_period_ms, thesis_rms;
};

struct RateRun {
  double rate_hz = 0, period = 0;
  problems::SampledTreeResult result;
  problems::TrajectoryDeviation deviation;
  int thesis_row = -1;  // index into the Table 5.4 rows, or -1
  bool tracked = false;
};

int thesis_row_of(const SweepSetup& s, double period) {
  for (std::size_t k = 0; k < s.thesis_period_ms.size(); ++k)
    if (std::abs(s.thesis_period_ms[k] - 1e3 * period) < 0.006) return static_cast<int>(k);
  return -1;
}

double thesis_rms_of(const SweepSetup& s, double period) {
  for (std::size_t k = 0; k < s.thesis_rms_period_ms.size(); ++k)
    if (std::abs(s.thesis_rms_period_ms[k] - 1e3 * period) < 0.006) return s.thesis_rms[k];
  return NAN;
}

class SweepExperiment : public Experiment {
 public:
  explicit SweepExperiment(SweepSetup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    auto j = s_.pair.inputs();
    j["loop"].erase("sample_period_s");
    j["sweep"] = {{"sample_rates_hz", s_.rates_hz},
                  {"reference_rate_hz", s_.reference_rate_hz},
                  {"rms_grid_step_s", s_.rms_grid_step}};
    if (s_.has_thesis) {
      j["thesis"] = {{"table", "5.4"},
                     {"sample_periods_ms", s_.thesis_period_ms},
                     {"z0_m", s_.thesis_z0},
                     {"zdot0_mps", s_.thesis_zdot0},
                     {"consensus_time_s", s_.thesis_time},
                     {"rms_sample_periods_ms", s_.thesis_rms_period_ms},
                     {"rms_deviation_units", s_.thesis_rms}};
    }
    return j;
  }

  ExperimentResult run() const override {
    const auto setup = s_.pair.setup();
    std::vector<RateRun> runs;
    const RateRun* reference = nullptr;
    for (double rate : s_.rates_hz) {
      RateRun r;
      r.rate_hz = rate;
      r.period = 1.0 / rate;
      problems::SampledTreeOptions o = s_.pair.loop;
      o.sample_period = r.period;
      r.result = problems::simulate_sampled_tree(setup, o);
      const auto& a = r.result.agents[1];
      r.tracked = a.handed_off() && a.reached_consensus() &&
                  !(a.max_separation > o.communication_radius);
      r.thesis_row = thesis_row_of(s_, r.period);
      runs.push_back(std::move(r));
    }
    for (const auto& r : runs)
      if (r.rate_hz == s_.reference_rate_hz) reference = &r;
    const auto ref_traj = problems::difference_trajectory(reference->result.record, 1);
    for (auto& r : runs)
      r.deviation = problems::rms_deviation(
          ref_traj, problems::difference_trajectory(r.result.record, 1), s_.rms_grid_step);

    // t_mean as in Table 5.4: the mean consensus time over the thesis's sampling periods (over
    // every period when the config has no [thesis] table).
    double sum = 0;
    int count = 0;
    for (const auto& r : runs)
      if ((r.thesis_row >= 0 || !s_.has_thesis) && r.result.agents[1].reached_consensus()) {
        sum += r.result.agents[1].consensus_time;
        ++count;
      }
    const double t_mean = count ? sum / count : NAN;
    double thesis_mean = 0;
    for (double t : s_.thesis_time) thesis_mean += t;
    thesis_mean /= static_cast<double>(s_.thesis_time.size());

    const bool th = s_.has_thesis;
    std::vector<std::string> columns = {"rate_hz", "sample_period_s", "z0_m", "zdot0_mps", "handoff_time_s",
                                        "consensus_time_s", "consensus_minus_mean_s", "rms_position_m",
                                        "rms_velocity_mps", "rms_combined", "overshoot_m", "max_separation_m",
                                        "tracked"};
    if (th) columns.insert(columns.end(), {"thesis_consensus_time_s", "thesis_rms"});
    common::CsvTable sweep(columns);
    common::CsvTable traj({"rate_hz", "sample_period_s", "t_s", "e_m", "e_rate_mps", "u_mps2"});
    std::ostringstream md;
    md << "| T_s (ms) | z(0) (m) | z'(0) (m/s) | t_bar (s) | t_bar - t_mean (s) | "
       << (th ? "thesis t_bar (s) | thesis t_bar - t_mean (s) | " : "")
       << "hand-off (s) | RMS dev. e (m) | RMS dev. e' (m/s) | RMS dev. combined | "
       << (th ? "thesis RMS dev. | " : "") << "overshoot (m) | tracks |\n"
       << (th ? "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
              : "|---|---|---|---|---|---|---|---|---|---|---|\n");
    nlohmann::json rows = nlohmann::json::array();
    double first_failure_hz = NAN;
    bool rms_grows = true;
    double previous_rms = -1;
    for (const auto& r : runs) {
      const auto& a = r.result.agents[1];
      const auto& rec = r.result.record;
      const double z0 = rec.at(rec.e, 0, 1), zd0 = rec.at(rec.e_rate, 0, 1);
      const double thesis_t = r.thesis_row >= 0 ? s_.thesis_time[r.thesis_row] : NAN;
      const double thesis_rms = thesis_rms_of(s_, r.period);
      std::vector<double> row = {r.rate_hz, r.period, z0, zd0, a.handoff_time, a.consensus_time,
                                 a.consensus_time - t_mean, r.deviation.position, r.deviation.velocity,
                                 r.deviation.combined, a.overshoot, a.max_separation, r.tracked ? 1.0 : 0.0};
      if (th) row.insert(row.end(), {thesis_t, thesis_rms});
      sweep.add_row(row);
      for (std::size_t j = 0; j < rec.samples(); ++j)
        traj.add_row({r.rate_hz, r.period, rec.t[j], rec.at(rec.e, j, 1), rec.at(rec.e_rate, j, 1),
                      rec.at(rec.u, j, 1)});
      md << "| " << fixed(1e3 * r.period) << " | " << fixed(z0) << " | " << fixed(zd0) << " | "
         << fixed(a.consensus_time) << " | " << fixed(a.consensus_time - t_mean) << " | ";
      if (th) md << fixed(thesis_t) << " | " << fixed(thesis_t - thesis_mean) << " | ";
      md << fixed(a.handoff_time) << " | " << fixed(r.deviation.position, 4) << " | "
         << fixed(r.deviation.velocity, 4) << " | " << fixed(r.deviation.combined, 4) << " | ";
      if (th) md << fixed(thesis_rms) << " | ";
      md << fixed(a.overshoot, 3) << " | " << (r.tracked ? "yes" : "no") << " |\n";
      if (!r.tracked && std::isnan(first_failure_hz)) first_failure_hz = r.rate_hz;
      if (r.tracked && &r != reference) {
        rms_grows = rms_grows && r.deviation.combined > previous_rms;
        previous_rms = r.deviation.combined;
      }
      rows.push_back({{"rate_hz", r.rate_hz},
                      {"sample_period_s", r.period},
                      {"handoff_time_s", number_or_null(a.handoff_time)},
                      {"consensus_time_s", number_or_null(a.consensus_time)},
                      {"rms_position_m", r.deviation.position},
                      {"rms_velocity_mps", r.deviation.velocity},
                      {"rms_combined", r.deviation.combined},
                      {"overshoot_m", a.overshoot},
                      {"max_separation_m", a.max_separation},
                      {"tracked", r.tracked}});
    }
    if (th) md << "| mean (t_mean) | | | " << fixed(t_mean) << " | | " << fixed(thesis_mean) << " | | | | | | | | |\n";
    else md << "| mean (t_mean) | | | " << fixed(t_mean) << " | | | | | | | |\n";

    ExperimentResult result;
    result.tables = {{"sweep.csv", sweep}, {"trajectories.csv", traj}};
    const nlohmann::json plot = {{"reference_rate_hz", s_.reference_rate_hz}};  // for the plot step
    result.texts = {{"sweep.md", md.str()}, {"plot_parameters.json", plot.dump(2) + "\n"}};
    result.outputs = {{"runs", rows},
                      {"t_mean_s", number_or_null(t_mean)},
                      {"first_failing_rate_hz", number_or_null(first_failure_hz)},
                      {"rms_grows_with_sample_period", rms_grows}};
    if (th) {
      // The thesis's seven rates must all track; beyond them a failure is the expected finding.
      bool thesis_rates_track = true;
      for (const auto& r : runs)
        if (r.thesis_row >= 0) thesis_rates_track = thesis_rates_track && r.tracked;
      result.outputs["thesis_t_mean_s"] = thesis_mean;
      result.outputs["thesis_rates_track"] = thesis_rates_track;
      result.success = thesis_rates_track;
      result.status = thesis_rates_track ? "every thesis sampling period tracks"
                                         : "a thesis sampling period failed to track";
    } else {
      // Without the thesis's rates, the reference rate (the finest) must track.
      result.success = reference->tracked;
      result.status = reference->tracked ? "the reference sampling period tracks"
                                         : "the reference sampling period failed to track";
    }
    return result;
  }

 private:
  SweepSetup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  SweepSetup s;
  if (root.table("loop").has("sample_period_s"))
    root.table("loop").fail("sample_period_s", "is not used by a sweep: list the rates in "
                                               "sweep.sample_rates_hz");
  s.pair = read_pair(root);
  const ConfigTable sweep = root.table("sweep");
  s.rates_hz = sweep.numbers("sample_rates_hz", Range{0.0, 1e5, false, true}, 1, 100);
  for (std::size_t k = 1; k < s.rates_hz.size(); ++k)
    if (!(s.rates_hz[k] < s.rates_hz[k - 1]))
      sweep.fail("sample_rates_hz", "must be strictly decreasing (sampling periods increasing)");
  s.reference_rate_hz = sweep.number("reference_rate_hz", Range::positive());
  if (std::find(s.rates_hz.begin(), s.rates_hz.end(), s.reference_rate_hz) == s.rates_hz.end())
    sweep.fail("reference_rate_hz", "must be one of sample_rates_hz");
  s.rms_grid_step = sweep.number_or("rms_grid_step_s", 1e-3, Range{0.0, 1.0, false, true});
  for (double rate : s.rates_hz)
    if (s.pair.loop.duration * rate > 1e7)
      sweep.fail("sample_rates_hz", "gives more than 1e7 samples within loop.duration_s");
  if (const auto thesis = root.optional_table("thesis")) {
    s.has_thesis = true;
    s.thesis_period_ms = thesis->numbers("sample_periods_ms", Range::positive(), 1);
    const std::size_t n = s.thesis_period_ms.size();
    s.thesis_z0 = thesis->numbers("z0_m", Range::any(), n, n);
    s.thesis_zdot0 = thesis->numbers("zdot0_mps", Range::any(), n, n);
    s.thesis_time = thesis->numbers("consensus_time_s", Range::non_negative(), n, n);
    s.thesis_rms_period_ms = thesis->numbers("rms_sample_periods_ms", Range::positive());
    const std::size_t m = s.thesis_rms_period_ms.size();
    s.thesis_rms = thesis->numbers("rms_deviation_units", Range::non_negative(), m, m);
  }
  return std::make_unique<SweepExperiment>(std::move(s));
}

}  // namespace

ExperimentKind consensus_sampling_kind() {
  return {"consensus_sampling_sweep",
          "Thesis 5.6.5, Table 5.4: consensus time and trajectory deviation against the sampling "
          "period",
          parse, "consensus_sampling.py"};
}

}  // namespace mast::experiments
