// Thesis 6.2 against 6.3.2: the consensus agents of (6.1) fed only by the
// packets a protocol delivers (dynamics/protocol/consensus_cosimulation.hpp), so the protocol,
// its rate and its losses show up in the time to consensus. Cases name a network (an ideal
// periodic exchange, TDMA, CSMA/CA), optionally their own channel loss and their own agents
// (random in an area instead of the [consensus] initial positions); each runs over seeded runs.
#include <cmath>
#include <memory>
#include <sstream>

#include "mast/dynamics/protocol/consensus_cosimulation.hpp"
#include "mast/dynamics/protocol/ideal_exchange.hpp"
#include "mast/experiments/consensus/network_config.hpp"
#include "mast/experiments/protocol/protocol_config.hpp"
#include "mast/experiments/protocol/protocol_kinds.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
namespace {

namespace dp = dynamics::protocol;
using common::fixed;

struct Case {
  std::string name, network;  // ideal | tdma | csma
  double period = 0.32, rate = 10;  // ideal: s; csma: Hz
  dp::ChannelOptions channel;
  int random_agents = 0;      // > 0: that many agents uniform in the area instead of initial_m
  double width = 0, height = 0;
};

struct ConsensusOverConfig {
  int runs = 3;
  std::uint64_t seed = 1;
  Eigen::MatrixX2d p0;
  dp::CosimOptions cosim;
  protocol::ClockSpread clocks;
  dp::TdmaProtocolOptions tdma;
  dp::CsmaOptions csma;
  std::vector<Case> cases;
};

class ConsensusOverExperiment : public Experiment {
 public:
  explicit ConsensusOverExperiment(ConsensusOverConfig c) : c_(std::move(c)) { c_.tdma.record_timeline = false; }

  nlohmann::json inputs() const override {
    nlohmann::json cases = nlohmann::json::array();
    for (const auto& k : c_.cases)
      cases.push_back({{"name", k.name}, {"network", k.network}, {"ideal_period_s", k.period}, {"csma_rate_hz", k.rate},
                       {"channel", protocol::channel_inputs(k.channel)}, {"random_agents", k.random_agents},
                       {"area_m", {k.width, k.height}}});
    const auto& o = c_.cosim;
    return {{"consensus", {{"runs", c_.runs}, {"first_seed", c_.seed}, {"duration_s", o.duration},
                           {"form", consensus::form_name(o.form)}, {"damping_per_s", o.damping},
                           {"max_speed_mps", o.max_speed}, {"neighbour_timeout_s", o.neighbour_timeout},
                           {"consensus_radius_m", o.consensus_radius}, {"initial_m", consensus::points_json(c_.p0)}}},
            {"clocks", c_.clocks.inputs()}, {"tdma", protocol::tdma_inputs(c_.tdma)},
            {"csma", protocol::csma_inputs(c_.csma)}, {"cases", cases}};
  }

  ExperimentResult run() const override {
    common::CsvTable table({"case", "agents", "runs", "reached", "time_to_consensus_s", "time_sd_s", "time_max_s",
                             "eta_r", "worst_outage_s", "final_disagreement_m"});
    common::CsvTable traces({"case", "t_s", "disagreement_m"});
    std::ostringstream md;
    md << "| case | agents | runs reaching consensus | time to consensus (s) | eta_r | worst outage (s) | final "
          "disagreement (m) |\n|---|---|---|---|---|---|---|\n";
    nlohmann::json rows = nlohmann::json::array();
    bool tdma_always = true;
    for (std::size_t k = 0; k < c_.cases.size(); ++k) {
      const Case& cs = c_.cases[k];
      std::vector<double> times, etas, finals;
      double worst = 0;
      int reached = 0, n = 0;
      for (int r = 0; r < c_.runs; ++r) {
        const std::uint64_t seed = c_.seed + 1000 * k + static_cast<std::uint64_t>(r);
        const Eigen::MatrixX2d p0 =
            cs.random_agents > 0 ? protocol::random_positions(cs.random_agents, cs.width, cs.height, seed) : c_.p0;
        n = static_cast<int>(p0.rows());
        auto net = make_network(cs, n, seed);
        const auto res = dp::simulate_consensus_over(*net, p0, Eigen::MatrixX2d::Zero(n, 2), c_.cosim);
        if (std::isfinite(res.time_to_consensus)) {
          ++reached;
          times.push_back(res.time_to_consensus);
        }
        double eta = 0;
        for (double e : dp::reception_efficiency(res.log)) eta += e / n;
        etas.push_back(eta);
        finals.push_back(res.disagreement.back());
        worst = std::max(worst, res.log.worst_outage_until_end());
        if (r == 0)
          for (std::size_t i = 0; i < res.times.size(); ++i) traces.add_row({static_cast<double>(k), res.times[i], res.disagreement[i]});
      }
      if (cs.network == "tdma") tdma_always = tdma_always && reached == c_.runs;
      const auto t = protocol::mean_sd(times), e = protocol::mean_sd(etas), f = protocol::mean_sd(finals);
      table.add_row({static_cast<double>(k), static_cast<double>(n), static_cast<double>(c_.runs), static_cast<double>(reached),
                     t.mean, t.sd, t.max, e.mean, worst, f.mean});
      md << "| " << cs.name << " | " << n << " | " << reached << " of " << c_.runs << " | " << fixed(t.mean, 2) << " +- "
         << fixed(t.sd, 2) << " | " << fixed(100 * e.mean, 2) << " % | " << fixed(worst, 3) << " | " << fixed(f.mean, 2)
         << " |\n";
      rows.push_back({{"name", cs.name}, {"network", cs.network}, {"agents", n}, {"runs_reaching_consensus", reached},
                      {"time_to_consensus_s", number_or_null(t.mean)}, {"time_sd_s", number_or_null(t.sd)},
                      {"eta_r", e.mean}, {"worst_outage_s", worst}, {"final_disagreement_m", f.mean}});
    }
    nlohmann::json names = nlohmann::json::array();
    for (const auto& cs : c_.cases) names.push_back(cs.name);
    const nlohmann::json plot = {{"cases", names}, {"consensus_radius_m", c_.cosim.consensus_radius}};
    ExperimentResult result;
    result.tables = {{"consensus_over_protocol.csv", table}, {"disagreement.csv", traces}};
    result.texts = {{"consensus_over_protocol.md", md.str()}, {"plot_parameters.json", plot.dump(2) + "\n"}};
    result.outputs = {{"cases", rows}, {"tdma_reaches_consensus_in_every_run", tdma_always}};
    result.success = tdma_always;
    result.status = tdma_always ? "consensus over TDMA in every run" : "a TDMA run did not reach consensus";
    return result;
  }

 private:
  std::unique_ptr<dp::PacketNetwork> make_network(const Case& cs, int n, std::uint64_t seed) const {
    if (cs.network == "ideal") return std::make_unique<dp::IdealExchange>(n, cs.period, cs.channel.range);
    if (cs.network == "tdma") return std::make_unique<dp::TdmaProtocol>(c_.clocks.draw(n, seed), c_.tdma, cs.channel, seed);
    dp::CsmaOptions o = c_.csma;
    o.rate_hz = cs.rate;
    return std::make_unique<dp::CsmaCa>(n, o, cs.channel, seed);
  }
  ConsensusOverConfig c_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  ConsensusOverConfig c;
  const ConfigTable s = root.table("consensus");
  c.runs = static_cast<int>(s.integer("runs", Range::between(1, 1000)));
  c.seed = static_cast<std::uint64_t>(s.integer_or("first_seed", 1, Range::between(0, 1e15)));
  c.cosim.duration = s.number("duration_s", Range{0.0, 1e5, false, true});
  const std::string form = s.choice_or("form", "centroid", {"centroid", "laplacian"});
  c.cosim.form = form == "centroid" ? dynamics::InteractionForm::centroid : dynamics::InteractionForm::laplacian;
  c.cosim.damping = s.number("damping_per_s", Range::positive());
  c.cosim.max_speed = s.number_or("max_speed_mps", 0.0, Range::non_negative());
  c.cosim.neighbour_timeout = s.number("neighbour_timeout_s", Range::positive());
  c.cosim.consensus_radius = s.number_or("consensus_radius_m", 5.0, Range::positive());
  c.p0 = consensus::read_points(s, "initial_m", 0);
  c.clocks = protocol::read_clocks(root);
  c.tdma = protocol::read_tdma(root);
  const dp::ChannelOptions channel = protocol::read_channel(root);
  c.csma = protocol::read_csma(root, c.tdma.frame_bytes);
  for (const auto& t : root.tables("case")) {
    Case k;
    k.name = t.string("name");
    k.network = t.choice("network", {"ideal", "tdma", "csma"});
    if (k.network == "ideal") k.period = t.number("period_s", Range{0.0, 1e3, false, true});
    if (k.network == "csma") k.rate = t.number("rate_hz", Range{0.0, 1e4, false, true});
    k.channel = channel;
    if (t.has("loss")) k.channel.loss = protocol::read_loss(t.table("loss"));
    if (t.has("random_agents")) {
      k.random_agents = static_cast<int>(t.integer("random_agents", Range::between(2, 200)));
      const auto area = t.numbers("area_m", Range::positive(), 2, 2);
      k.width = area[0];
      k.height = area[1];
    }
    try {
      const int n = k.random_agents > 0 ? k.random_agents : static_cast<int>(c.p0.rows());
      if (k.network == "tdma") c.tdma.validate(n);
      if (k.network == "csma") {
        dp::CsmaOptions o = c.csma;
        o.rate_hz = k.rate;
        o.validate();
      }
    } catch (const std::invalid_argument& e) {
      t.fail("network", e.what());
    }
    c.cases.push_back(std::move(k));
  }
  if (c.cases.empty()) root.fail("case", "needs at least one [[case]]");
  return std::make_unique<ConsensusOverExperiment>(std::move(c));
}

}  // namespace

ExperimentKind protocol_consensus_kind() {
  return {"protocol_consensus", "Consensus (6.1) fed only by delivered packets: ideal, TDMA, CSMA/CA",
          parse, "protocol_consensus.py"};
}

}  // namespace mast::experiments
