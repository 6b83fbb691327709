#include "mast/experiments/consensus/network_config.hpp"

#include <cmath>

#include <algorithm>
#include <stdexcept>

namespace mast::experiments::consensus {

Eigen::MatrixX2d read_points(const ConfigTable& table, const std::string& key, int rows) {
  const auto m = table.matrix(key);
  if (m.empty() || m.front().size() != 2) table.fail(key, "must be rows [x, y] (m)");
  if (rows > 0 && static_cast<int>(m.size()) != rows)
    table.fail(key, "must have " + std::to_string(rows) + " rows, one per agent");
  Eigen::MatrixX2d p(static_cast<Eigen::Index>(m.size()), 2);
  for (std::size_t i = 0; i < m.size(); ++i) p.row(static_cast<Eigen::Index>(i)) << m[i][0], m[i][1];
  return p;
}

std::vector<std::pair<int, int>> read_edges(const ConfigTable& table, const std::string& key, int agents) {
  std::vector<std::pair<int, int>> edges;
  const auto rows = table.matrix(key);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (rows[k].size() != 2) table.fail_element(key, {k}, "has " + std::to_string(rows[k].size()) + " ids, expected a pair [i, j]");
    for (std::size_t j = 0; j < 2; ++j) {
      const double id = rows[k][j];
      if (id != std::floor(id) || id < 0 || id >= agents) {
        table.fail_element(key, {k, j}, "is not a valid agent id (expected an integer in [0, " +
                                            std::to_string(agents - 1) + "])");
      }
    }
    if (rows[k][0] == rows[k][1]) table.fail_element(key, {k}, "is an edge from an agent to itself");
    edges.emplace_back(static_cast<int>(rows[k][0]), static_cast<int>(rows[k][1]));
  }
  return edges;
}

NetworkConfig read_network(const ConfigTable& t, bool want_edges) {
  NetworkConfig c;
  c.form = t.choice_or("form", "centroid", {"centroid", "laplacian"}) == "laplacian"
               ? dynamics::InteractionForm::laplacian
               : dynamics::InteractionForm::centroid;
  c.damping = t.number("damping_per_s", Range{0.0, 1e3, false, true});
  c.p0 = read_points(t, "initial_m", 0);
  if (c.p0.rows() < 2 || c.p0.rows() > 100) t.fail("initial_m", "must list 2..100 agents");
  c.v0 = t.has("initial_velocity_mps") ? read_points(t, "initial_velocity_mps", c.agents())
                                       : Eigen::MatrixX2d::Zero(c.agents(), 2);
  if (want_edges) {
    c.edges = read_edges(t, "edges", c.agents());
    try {
      dynamics::consensus_weights(dynamics::interaction_matrix(c.graph(), c.form));
    } catch (const std::invalid_argument&) {
      t.fail("edges", "do not give a connected graph (Theorem 4 needs one)");
    }
  }
  return c;
}

dynamics::CommunicationGraph NetworkConfig::graph() const {
  return dynamics::graph_from_edges(agents(), edges);
}

std::string form_name(dynamics::InteractionForm form) {
  return form == dynamics::InteractionForm::laplacian ? "laplacian" : "centroid";
}

nlohmann::json points_json(const Eigen::MatrixX2d& p) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < p.rows(); ++i) a.push_back({p(i, 0), p(i, 1)});
  return a;
}

nlohmann::json NetworkConfig::inputs() const {
  nlohmann::json j = {{"form", form_name(form)},
                      {"damping_per_s", damping},
                      {"initial_m", points_json(p0)},
                      {"initial_velocity_mps", points_json(v0)}};
  if (!edges.empty()) j["edges"] = edges;
  return j;
}

double diameter(const Eigen::MatrixX2d& p) {
  double d = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (Eigen::Index j = i + 1; j < p.rows(); ++j) d = std::max(d, (p.row(i) - p.row(j)).norm());
  return d;
}

}  // namespace mast::experiments::consensus
