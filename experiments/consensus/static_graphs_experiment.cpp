// Experiment 2 (thesis 6.3.2, Tables 6.4-6.5, Figs. 6.9-6.11): consensus (6.1) on a static
// graph, one case per table (2(a) the path graph of three physical units, 2(b) the complete
// graph of three physical and three virtual units). Per case: the exact solution
// x(t) = exp(alpha t) x(0) of (6.2) per axis on an output grid, the consensus point Theorem 4
// predicts (errata 6 of docs/errata.md: sum_i w_i (p_i(0) + v_i(0) / gamma), w the normalised left
// null vector of L), the simulated final point, the time from which every pair stays within the
// thesis's 5 m, and the thesis's final positions beside them.
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <sstream>
#include <vector>

#include "mast/experiments/consensus/consensus_ch6_kinds.hpp"
#include "mast/experiments/consensus/network_config.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
namespace {

using common::fixed;

struct StaticCase {
  std::string name, title, thesis_table;
  consensus::NetworkConfig net;
  Eigen::MatrixX2d thesis_final;
  double thesis_time = 0;
};

struct StaticSetup {
  std::vector<StaticCase> cases;
  double duration = 30, sample = 0.05, consensus_distance = 5;
};

class StaticGraphsExperiment : public Experiment {
 public:
  explicit StaticGraphsExperiment(StaticSetup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    nlohmann::json cases = nlohmann::json::array();
    for (const auto& c : s_.cases)
      cases.push_back({{"name", c.name},
                       {"title", c.title},
                       {"thesis_table", c.thesis_table},
                       {"network", c.net.inputs()},
                       {"thesis_final_m", consensus::points_json(c.thesis_final)},
                       {"thesis_consensus_time_s", c.thesis_time}});
    return {{"simulation",
             {{"duration_s", s_.duration},
              {"sample_interval_s", s_.sample},
              {"consensus_distance_m", s_.consensus_distance}}},
            {"cases", cases}};
  }

  ExperimentResult run() const override {
    common::CsvTable traj({"case", "t_s", "agent", "x_m", "y_m", "vx_mps", "vy_mps"});
    common::CsvTable points({"case", "agent", "initial_x_m", "initial_y_m", "simulated_final_x_m",
                              "simulated_final_y_m", "predicted_x_m", "predicted_y_m",
                              "thesis_final_x_m", "thesis_final_y_m"});
    std::ostringstream md;
    nlohmann::json out = nlohmann::json::array();
    double worst_gap = 0;
    const int steps = static_cast<int>(std::ceil(s_.duration / s_.sample - 1e-9));
    for (std::size_t ci = 0; ci < s_.cases.size(); ++ci) {
      const auto& c = s_.cases[ci];
      const int n = c.net.agents();
      const Eigen::MatrixXd L = dynamics::interaction_matrix(c.net.graph(), c.net.form);
      const Eigen::MatrixXd alpha = dynamics::consensus_closed_loop(L, c.net.damping);
      const Eigen::VectorXd w = dynamics::consensus_weights(L);
      Eigen::Vector2d predicted;
      for (int a = 0; a < 2; ++a)
        predicted(a) = dynamics::consensus_point(L, c.net.p0.col(a), c.net.v0.col(a), c.net.damping);
      Eigen::MatrixXd x0(2 * n, 2);
      x0 << c.net.p0, c.net.v0;
      double t_consensus = NAN, max_speed = 0;
      Eigen::MatrixX2d final_p(n, 2);
      for (int k = 0; k <= steps; ++k) {
        const double t = std::min(s_.duration, k * s_.sample);
        const Eigen::MatrixXd x = (alpha * t).exp() * x0;
        const Eigen::MatrixX2d p = x.topRows(n), v = x.bottomRows(n);
        for (int i = 0; i < n; ++i) {
          traj.add_row({static_cast<double>(ci), t, static_cast<double>(i), p(i, 0), p(i, 1), v(i, 0), v(i, 1)});
          max_speed = std::max(max_speed, v.row(i).norm());
        }
        if (consensus::diameter(p) <= s_.consensus_distance) {
          if (std::isnan(t_consensus)) t_consensus = t;
        } else {
          t_consensus = NAN;
        }
        final_p = p;
      }
      double gap = 0;
      for (int i = 0; i < n; ++i) {
        gap = std::max(gap, (final_p.row(i).transpose() - predicted).norm());
        const bool has_thesis = i < c.thesis_final.rows();
        points.add_row({static_cast<double>(ci), static_cast<double>(i), c.net.p0(i, 0), c.net.p0(i, 1),
                        final_p(i, 0), final_p(i, 1), predicted(0), predicted(1),
                        has_thesis ? c.thesis_final(i, 0) : NAN, has_thesis ? c.thesis_final(i, 1) : NAN});
      }
      worst_gap = std::max(worst_gap, gap);
      const Eigen::Vector2d thesis_mean = c.thesis_final.colwise().mean().transpose();
      const Eigen::Vector2d plain_mean = c.net.p0.colwise().mean().transpose();
      md << "### " << c.title << " (thesis Table " << c.thesis_table << ")\n\n"
         << "Predicted consensus point (Theorem 4, errata 6): (" << fixed(predicted(0)) << ", "
         << fixed(predicted(1)) << ") m; simulated final point after " << fixed(s_.duration, 1)
         << " s within " << fixed(gap, 6) << " m of it; mean of the thesis's final positions ("
         << fixed(thesis_mean(0)) << ", " << fixed(thesis_mean(1)) << ") m; plain mean of the "
         << "initial positions (" << fixed(plain_mean(0)) << ", " << fixed(plain_mean(1)) << ") m.\n"
         << "Time to consensus (every pair within " << fixed(s_.consensus_distance, 1)
         << " m): " << fixed(t_consensus) << " s (thesis " << fixed(c.thesis_time) << " s).\n\n"
         << "| node | initial (m) | simulated final (m) | predicted (m) | thesis final (m) |\n"
         << "|---|---|---|---|---|\n";
      for (int i = 0; i < n; ++i) {
        md << "| " << i + 1 << " | (" << fixed(c.net.p0(i, 0)) << ", " << fixed(c.net.p0(i, 1)) << ") | ("
           << fixed(final_p(i, 0)) << ", " << fixed(final_p(i, 1)) << ") | (" << fixed(predicted(0))
           << ", " << fixed(predicted(1)) << ") | ";
        if (i < c.thesis_final.rows())
          md << "(" << fixed(c.thesis_final(i, 0)) << ", " << fixed(c.thesis_final(i, 1)) << ")";
        md << " |\n";
      }
      md << "\n";
      out.push_back({{"name", c.name},
                     {"thesis_table", c.thesis_table},
                     {"consensus_weights", std::vector<double>(w.data(), w.data() + w.size())},
                     {"predicted_consensus_point_m", {predicted(0), predicted(1)}},
                     {"simulated_final_m", consensus::points_json(final_p)},
                     {"max_distance_final_to_predicted_m", gap},
                     {"plain_mean_initial_m", {plain_mean(0), plain_mean(1)}},
                     {"thesis_final_m", consensus::points_json(c.thesis_final)},
                     {"thesis_final_mean_m", {thesis_mean(0), thesis_mean(1)}},
                     {"thesis_mean_minus_predicted_m", (thesis_mean - predicted).norm()},
                     {"consensus_time_s", number_or_null(t_consensus)},
                     {"thesis_consensus_time_s", c.thesis_time},
                     {"max_speed_mps", max_speed}});
    }
    ExperimentResult result;
    result.tables = {{"trajectories.csv", traj}, {"points.csv", points}};
    nlohmann::json titles = nlohmann::json::array();
    for (const auto& c : s_.cases) titles.push_back(c.title);
    result.texts = {{"points.md", md.str()},
                    {"plot_parameters.json", nlohmann::json{{"titles", titles}}.dump(2) + "\n"}};
    result.outputs = {{"cases", out}, {"max_distance_final_to_predicted_m", worst_gap}};
    result.success = worst_gap < 1e-3;
    result.status = result.success ? "the simulated final points equal Theorem 4's prediction"
                                   : "a simulated final point is more than 1 mm from the prediction "
                                     "(lengthen simulation.duration_s)";
    return result;
  }

 private:
  StaticSetup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  StaticSetup s;
  const ConfigTable sim = root.table("simulation");
  s.duration = sim.number("duration_s", Range{0.0, 1e4, false, true});
  s.sample = sim.number_or("sample_interval_s", 0.05, Range{0.0, 100.0, false, true});
  if (s.duration / s.sample > 1e5) sim.fail("sample_interval_s", "gives more than 1e5 samples");
  s.consensus_distance = sim.number_or("consensus_distance_m", 5.0, Range::positive());
  const auto cases = root.tables("case");
  if (cases.empty()) root.fail("case", "must list at least one [[case]]");
  for (const auto& t : cases) {
    StaticCase c;
    c.name = t.string("name");
    c.title = t.string_or("title", c.name);
    c.thesis_table = t.string("thesis_table");
    c.net = consensus::read_network(t, true);
    c.thesis_final = consensus::read_points(t, "thesis_final_m", 0);
    if (c.thesis_final.rows() > c.net.agents()) t.fail("thesis_final_m", "has more rows than agents");
    c.thesis_time = t.number("thesis_consensus_time_s", Range::non_negative());
    s.cases.push_back(std::move(c));
  }
  return std::make_unique<StaticGraphsExperiment>(std::move(s));
}

}  // namespace

ExperimentKind consensus_static_graphs_kind() {
  return {"consensus_static_graphs",
          "Thesis 6.3.2, Experiment 2 (Tables 6.4-6.5): static path and complete graphs, "
          "Theorem 4's consensus point",
          parse, "consensus_static_graphs.py"};
}

}  // namespace mast::experiments
