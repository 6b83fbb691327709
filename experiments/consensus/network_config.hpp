#pragma once
// Config pieces shared by the chapter 6 consensus experiments (thesis 6.3, Experiments 2, 3, 5):
// the [network] table (agents' initial states, interaction form, damping gamma and, where the
// graph is static, its edges) and small helpers for the results.
//   [network]
//   form = "centroid"                 # or "laplacian" (6.1); the thesis's units use the centroid
//   damping_per_s = 1.0               # gamma of (6.1) (the thesis's beta; errata 3 of docs/errata.md), > 0
//   initial_m = [[x, y], ...]         # one row per agent, m
//   initial_velocity_mps = [[vx, vy], ...]   # optional, default 0
//   edges = [[0, 1], [1, 2]]          # static graphs only: agent ids 0..n-1
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/dynamics/graphs/communication_graph.hpp"
#include "mast/experiments/config/config_table.hpp"

namespace mast::experiments::consensus {

struct NetworkConfig {
  dynamics::InteractionForm form = dynamics::InteractionForm::centroid;
  double damping = 1;  // 1/s
  Eigen::MatrixX2d p0, v0;
  std::vector<std::pair<int, int>> edges;  // empty when the graph is not static

  int agents() const { return static_cast<int>(p0.rows()); }
  dynamics::CommunicationGraph graph() const;
  nlohmann::json inputs() const;
};

/// Reads `table` (a [network] or [[case]] table). With want_edges, `edges` is required and the
/// graph must be connected (the message names the key). Throws InputError naming file:line:key.
NetworkConfig read_network(const ConfigTable& table, bool want_edges);

/// Reads a list of links [[i, j], ...] between agents 0..agents-1 (integer ids, no self-loops).
std::vector<std::pair<int, int>> read_edges(const ConfigTable& table, const std::string& key, int agents);

/// Reads an n x 2 matrix of finite numbers (rows [x, y]); `rows` = 0 accepts any count >= 1.
Eigen::MatrixX2d read_points(const ConfigTable& table, const std::string& key, int rows);

std::string form_name(dynamics::InteractionForm form);
/// max over pairs of ||p_i - p_j|| (m).
double diameter(const Eigen::MatrixX2d& p);
nlohmann::json points_json(const Eigen::MatrixX2d& p);

}  // namespace mast::experiments::consensus
