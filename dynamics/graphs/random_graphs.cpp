#include "mast/dynamics/graphs/random_graphs.hpp"

#include <stdexcept>
#include <string>

namespace mast::dynamics {

CommunicationGraph random_connected_graph(std::mt19937_64& rng, int n, double q) {
  if (n < 1) throw std::invalid_argument("random graph: n = " + std::to_string(n) + ", needs n >= 1");
  if (!(q >= 0 && q <= 1)) throw std::invalid_argument("random graph: q = " + std::to_string(q) + ", needs 0 <= q <= 1");
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<std::pair<int, int>> edges;
  for (int i = 1; i < n; ++i) edges.emplace_back(i, std::uniform_int_distribution<int>(0, i - 1)(rng));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (u01(rng) < q) edges.emplace_back(i, j);
  return graph_from_edges(n, edges);
}

}  // namespace mast::dynamics
