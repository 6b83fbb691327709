// TDMA against CSMA/CA (thesis 6.2). The thesis motivates its TDMA protocol by
// CSMA/CA's outages "up to 2 s" and its lack of a "guaranteed upper bound on the delay", but
// gives no load numbers; here both run on the same RadioChannel, every agent in range of every
// other, for each agent count of a list, over seeded runs:
//   TDMA            one data packet per node per frame, frame = n * slot + resync phase;
//   CSMA/CA         unslotted 802.15.4 CSMA/CA, every agent broadcasting at csma_rate_hz;
//   CSMA/CA (like)  optional: CSMA/CA at TDMA's per-node rate 1 / frame, the same number of
//                   packets as TDMA offers, so the comparison is also like-for-like in load.
// Per protocol and agent count: the offered load n * rate * airtime, the reception efficiency
// (6.6, errata 10 of docs/errata.md; mean over nodes, then over runs), the delivered update rate
// per link, the worst outage of any link (max over runs, open gaps to the end included), the 99th
// percentile of the closed outages pooled over runs, the mean latency, collided receptions and
// drops; for TDMA also its bound (1 + longest loss run) * frame + 2 * max slot error and whether
// every run's worst outage is within its own bound.
//
// Success: TDMA within its bound at every n, TDMA never collided, and the worst outage of
// CSMA/CA at csma_rate_hz non-decreasing over n and larger at the largest n than at the
// smallest: TDMA's worst outage is bounded by one frame plus the loss bursts, while CSMA/CA's
// grows with load.
//
// Config:
//   [comparison]
//   agents = [6, 12, 25, 50, 100]   # ascending, each in [2, 200]
//   runs = 3, duration_s = 120.0, area_m = [10.0, 10.0], first_seed = 1
//   csma_rate_hz = 10.0             # per agent
//   csma_at_tdma_rate = true        # optional (default true): also CSMA/CA at 1 / frame
//   [clocks], [tdma], [channel], [channel.loss]: protocol_config.hpp
//   [csma]                          # optional, every key optional (defaults: csma_ca.hpp)
//   frame_bytes (default: tdma's frame_bytes), unit_backoff_s, cca_s, turnaround_s, min_be,
//   max_be, max_backoffs, latest_only, queue_limit
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mast/dynamics/protocol/csma_ca.hpp"
#include "mast/experiments/protocol/protocol_config.hpp"
#include "mast/experiments/protocol/protocol_kinds.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
namespace {

namespace dp = dynamics::protocol;
using common::fixed;

// s per advance. The positions are static, so the window changes no result.
constexpr double kWindow = 0.02;

struct ComparisonConfig {
  std::vector<int> agents;
  int runs = 3;
  double duration = 120, width = 10, height = 10, csma_rate = 10;
  bool csma_at_tdma_rate = true;
  std::uint64_t seed = 1;
  protocol::ClockSpread clocks;
  dp::TdmaProtocolOptions tdma;
  dp::ChannelOptions channel;
  dp::CsmaOptions csma;
};

// protocol codes of the CSV's `protocol` column
enum Protocol { tdma = 0, csma = 1, csma_like = 2 };
const char* protocol_name(int p) {
  return p == tdma ? "TDMA" : p == csma ? "CSMA/CA" : "CSMA/CA at TDMA's rate";
}

struct Row {
  int protocol = 0, agents = 0, runs = 0;
  double rate = 0, load = 0, eta_r = 0, eta_r_sd = 0, update_hz = 0, worst = 0, p99 = NAN, latency = NAN;
  long collided = 0, dropped = 0, superseded = 0;
  double bound = NAN, frame = NAN;
  bool within = true;
  std::vector<double> longer;  // fraction of the outages longer than each of outage_grid()
};

// Outage lengths at which the distribution is tabulated: 1 ms to 100 s, 10 per decade.
std::vector<double> outage_grid() {
  std::vector<double> g;
  for (int k = 0; k <= 50; ++k) g.push_back(1e-3 * std::pow(10.0, k / 10.0));
  return g;
}

// Nearest-rank percentile; NaN for none.
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size(), std::max<std::size_t>(k, 1)) - 1];
}

// What every protocol row collects from its runs' traffic logs.
struct Pool {
  std::vector<double> eta_r, outages;
  double worst = 0, latency = 0, updates = 0;
  long deliveries = 0, collided = 0, dropped = 0;
  void add(const dp::TrafficLog& log, double duration) {
    const auto er = dp::reception_efficiency(log);
    double m = 0;
    for (double x : er) m += x / static_cast<double>(er.size());
    eta_r.push_back(m);
    outages.insert(outages.end(), log.outages.begin(), log.outages.end());
    worst = std::max(worst, log.worst_outage_until_end());
    for (double l : log.latency) latency += l;
    deliveries += static_cast<long>(log.latency.size());
    const double n = log.agents();
    updates += static_cast<double>(log.received.sum()) / (n * (n - 1) * duration);
    collided += log.collided;
    dropped += log.dropped;
  }
  void fill(Row& r, int runs) const {
    const auto e = protocol::mean_sd(eta_r);
    r.runs = runs;
    r.eta_r = e.mean;
    r.eta_r_sd = e.sd;
    r.update_hz = updates / runs;
    r.worst = worst;
    r.p99 = percentile(outages, 0.99);
    r.latency = deliveries ? latency / static_cast<double>(deliveries) : NAN;
    r.collided = collided;
    r.dropped = dropped;
    std::vector<double> sorted = outages;
    std::sort(sorted.begin(), sorted.end());
    for (double x : outage_grid()) {
      const auto above = sorted.end() - std::upper_bound(sorted.begin(), sorted.end(), x);
      r.longer.push_back(sorted.empty() ? NAN : static_cast<double>(above) / static_cast<double>(sorted.size()));
    }
  }
};

class TdmaVsCsmaExperiment : public Experiment {
 public:
  explicit TdmaVsCsmaExperiment(ComparisonConfig c) : c_(std::move(c)) { c_.tdma.record_timeline = false; }

  nlohmann::json inputs() const override {
    return {{"agents", c_.agents},
            {"runs", c_.runs},
            {"duration_s", c_.duration},
            {"area_m", {c_.width, c_.height}},
            {"first_seed", c_.seed},
            {"csma_rate_hz", c_.csma_rate},
            {"csma_at_tdma_rate", c_.csma_at_tdma_rate},
            {"clocks", c_.clocks.inputs()},
            {"tdma", protocol::tdma_inputs(c_.tdma)},
            {"channel", protocol::channel_inputs(c_.channel)},
            {"csma", protocol::csma_inputs(c_.csma)}};
  }

  ExperimentResult run() const override {
    std::vector<Row> rows;
    for (std::size_t k = 0; k < c_.agents.size(); ++k) {
      const int n = c_.agents[k];
      const double frame = c_.tdma.frame(n);
      std::vector<int> protocols{tdma, csma};
      if (c_.csma_at_tdma_rate) protocols.push_back(csma_like);
      for (int proto : protocols) {
        Row row;
        row.protocol = proto;
        row.agents = n;
        Pool pool;
        long superseded = 0;
        double bound = 0;
        for (int r = 0; r < c_.runs; ++r) {
          const std::uint64_t seed = c_.seed + 1000 * k + static_cast<std::uint64_t>(r);
          const Eigen::MatrixX2d pos = protocol::random_positions(n, c_.width, c_.height, seed);
          if (proto == tdma) {
            dp::TdmaProtocol p(c_.clocks.draw(n, seed), c_.tdma, c_.channel, seed);
            protocol::advance_static(p, p.setup_time() + c_.duration, pos, kWindow);
            pool.add(p.log(), c_.duration);
            const double b = p.outage_bound();
            bound = std::max(bound, b);
            row.within = row.within && p.log().worst_outage_until_end() <= b;
            row.frame = p.frame_length();
          } else {
            dp::CsmaOptions o = c_.csma;
            o.rate_hz = proto == csma ? c_.csma_rate : 1.0 / frame;
            dp::CsmaCa p(n, o, c_.channel, seed);
            protocol::advance_static(p, c_.duration, pos, kWindow);
            pool.add(p.log(), c_.duration);
            for (const auto& d : p.drops()) superseded += d.superseded;
          }
        }
        pool.fill(row, c_.runs);
        row.rate = proto == csma ? c_.csma_rate : 1.0 / frame;
        row.load = n * row.rate * airtime(proto == tdma ? c_.tdma.frame_bytes : c_.csma.frame_bytes);
        row.superseded = superseded;
        if (proto == tdma) row.bound = bound;
        rows.push_back(row);
      }
    }
    return report(rows);
  }

 private:
  double airtime(int bytes) const { return bytes * c_.channel.bits_per_byte / c_.channel.bit_rate; }

  ExperimentResult report(const std::vector<Row>& rows) const {
    common::CsvTable table({"protocol", "agents", "runs", "rate_per_node_hz", "offered_load", "eta_r", "eta_r_sd",
                             "updates_per_link_hz", "worst_outage_s", "p99_outage_s", "mean_latency_s",
                             "collided", "dropped", "superseded", "tdma_bound_s", "within_bound", "frame_s"});
    std::ostringstream md;
    md << "| protocol | agents | rate per node (Hz) | offered load | eta_r | updates per link (Hz) | worst outage (s) | "
          "p99 outage (s) | mean latency (ms) | collided | dropped | TDMA bound (s) | within |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    nlohmann::json out = nlohmann::json::array();
    bool tdma_bounded = true;
    long tdma_collided = 0;
    std::vector<double> csma_worst;
    for (const Row& r : rows) {
      const bool is_tdma = r.protocol == tdma;
      table.add_row({static_cast<double>(r.protocol), static_cast<double>(r.agents), static_cast<double>(r.runs), r.rate,
                     r.load, r.eta_r, r.eta_r_sd, r.update_hz, r.worst, r.p99, r.latency, static_cast<double>(r.collided),
                     static_cast<double>(r.dropped), static_cast<double>(r.superseded), r.bound,
                     is_tdma ? (r.within ? 1.0 : 0.0) : NAN, r.frame});
      md << "| " << protocol_name(r.protocol) << " | " << r.agents << " | " << fixed(r.rate, 3) << " | "
         << fixed(r.load, 3) << " | " << fixed(100 * r.eta_r, 2) << " +- " << fixed(100 * r.eta_r_sd, 2) << " % | "
         << fixed(r.update_hz, 3) << " | " << fixed(r.worst, 3) << " | " << fixed(r.p99, 3) << " | "
         << fixed(1000 * r.latency, 2) << " | " << r.collided << " | " << r.dropped << " | "
         << (is_tdma ? fixed(r.bound, 3) : std::string("-")) << " | "
         << (is_tdma ? (r.within ? "yes" : "NO") : "-") << " |\n";
      nlohmann::json j = {{"protocol", protocol_name(r.protocol)},
                          {"agents", r.agents},
                          {"runs", r.runs},
                          {"rate_per_node_hz", r.rate},
                          {"offered_load", r.load},
                          {"eta_r", number_or_null(r.eta_r)},
                          {"eta_r_sd", number_or_null(r.eta_r_sd)},
                          {"updates_per_link_hz", r.update_hz},
                          {"worst_outage_s", r.worst},
                          {"p99_outage_s", number_or_null(r.p99)},
                          {"mean_latency_s", number_or_null(r.latency)},
                          {"collided_receptions", r.collided},
                          {"dropped", r.dropped},
                          {"superseded", r.superseded}};
      if (is_tdma) {
        j["outage_bound_s"] = r.bound;
        j["within_bound"] = r.within;
        j["frame_s"] = r.frame;
        tdma_bounded = tdma_bounded && r.within;
        tdma_collided += r.collided;
      }
      if (r.protocol == csma) csma_worst.push_back(r.worst);
      out.push_back(j);
    }
    bool csma_grows = csma_worst.size() >= 2 && csma_worst.back() > csma_worst.front();
    for (std::size_t i = 1; i < csma_worst.size(); ++i) csma_grows = csma_grows && csma_worst[i] >= csma_worst[i - 1];
    md << "\nOffered load: agents x rate per node x airtime (" << fixed(1000 * airtime(c_.csma.frame_bytes), 3)
       << " ms per packet). Worst outage: longest gap between deliveries on any link over all runs, the open gap "
          "to the end included; p99: 99th percentile of the closed gaps pooled over runs. TDMA bound: (1 + longest "
          "run of lost packets on a link) x frame + 2 x largest slot error.\n";
    md << "\nTDMA within its bound at every n: " << (tdma_bounded ? "yes" : "NO") << "; TDMA collided receptions: "
       << tdma_collided << "; CSMA/CA worst outage at " << fixed(c_.csma_rate, 1) << " Hz non-decreasing in n and "
       << "larger at the largest n: " << (csma_grows ? "yes" : "NO") << ".\n";

    nlohmann::json plot = {{"protocols", {protocol_name(tdma), protocol_name(csma), protocol_name(csma_like)}},
                           {"csma_rate_hz", c_.csma_rate},
                           {"duration_s", c_.duration},
                           {"runs", c_.runs}};
    ExperimentResult result;
    common::CsvTable distribution({"protocol", "agents", "outage_s", "fraction_longer"});
    for (const Row& r : rows)
      for (std::size_t g = 0; g < r.longer.size(); ++g)
        distribution.add_row({static_cast<double>(r.protocol), static_cast<double>(r.agents), outage_grid()[g], r.longer[g]});
    result.tables = {{"comparison.csv", table}, {"outage_distribution.csv", distribution}};
    result.texts = {{"comparison.md", md.str()}, {"plot_parameters.json", plot.dump(2) + "\n"}};
    result.outputs = {{"rows", out},
                      {"tdma_within_bound", tdma_bounded},
                      {"tdma_collided_receptions", tdma_collided},
                      {"csma_worst_outage_grows_with_load", csma_grows},
                      {"csma_worst_outage_s", csma_worst}};
    result.success = tdma_bounded && tdma_collided == 0 && csma_grows;
    std::string why;
    if (!tdma_bounded) why += "a TDMA outage exceeded its bound; ";
    if (tdma_collided) why += "TDMA packets collided; ";
    if (!csma_grows) why += "CSMA/CA's worst outage did not grow with load; ";
    result.status = result.success ? "TDMA's worst outage within one frame per packet lost in a row, no TDMA collision; "
                                     "CSMA/CA's worst outage grows with load"
                                   : why.substr(0, why.size() - 2);
    return result;
  }

  ComparisonConfig c_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  ComparisonConfig c;
  const ConfigTable t = root.table("comparison");
  for (double a : t.numbers("agents", Range::between(2, 200), 1)) {
    if (a != std::floor(a)) t.fail("agents", "must hold whole numbers");
    if (!c.agents.empty() && a <= c.agents.back()) t.fail("agents", "must be strictly ascending");
    c.agents.push_back(static_cast<int>(a));
  }
  c.runs = static_cast<int>(t.integer("runs", Range::between(1, 1000)));
  c.duration = t.number("duration_s", Range{0.0, 1e5, false, true});
  const auto area = t.numbers("area_m", Range::positive(), 2, 2);
  c.width = area[0];
  c.height = area[1];
  c.seed = static_cast<std::uint64_t>(t.integer_or("first_seed", 1, Range::between(0, 1e15)));
  c.csma_rate = t.number("csma_rate_hz", Range{0.0, 1e4, false, true});
  c.csma_at_tdma_rate = t.boolean_or("csma_at_tdma_rate", true);
  c.clocks = protocol::read_clocks(root);
  c.tdma = protocol::read_tdma(root);
  c.channel = protocol::read_channel(root);
  c.csma = protocol::read_csma(root, c.tdma.frame_bytes);
  // "All agents in range": the area's diagonal within the radio range.
  if (std::hypot(c.width, c.height) > c.channel.range)
    t.fail("area_m", "has a diagonal beyond the channel's range_m = " + fixed(c.channel.range, 1) +
                         " (the comparison puts every agent in range of every other)");
  const double air = c.csma.frame_bytes * c.channel.bits_per_byte / c.channel.bit_rate;
  if (air <= c.csma.cca) {
    const std::string what = "leaves a CSMA/CA frame of " + fixed(1e6 * air, 1) +
                             " us, no longer than the CCA window (carrier sense could miss it)";
    if (root.has("csma")) root.table("csma").fail("cca_s", what);
    root.table("channel").fail("bit_rate_bps", what);  // frame_bytes >= 5 at the default rate is long enough
  }
  try {
    for (int n : c.agents) c.tdma.validate(n);
    c.channel.validate();
    dp::CsmaOptions o = c.csma;
    o.rate_hz = c.csma_rate;
    o.validate();
  } catch (const std::invalid_argument& e) {
    t.fail("agents", std::string("gives options the protocols reject: ") + e.what());
  }
  return std::make_unique<TdmaVsCsmaExperiment>(std::move(c));
}

}  // namespace

ExperimentKind protocol_tdma_vs_csma_kind() {
  return {"protocol_tdma_vs_csma",
          "Thesis 6.2: TDMA's bounded outage against CSMA/CA's, by agent count on the same channel", parse,
          "protocol_tdma_vs_csma.py"};
}

}  // namespace mast::experiments
