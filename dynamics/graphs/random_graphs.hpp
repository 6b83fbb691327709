#pragma once
// Random connected graphs for property tests, generated families and benchmarks.
#include <random>

#include "mast/dynamics/graphs/communication_graph.hpp"

namespace mast::dynamics {

/// A uniformly random recursive spanning tree on n agents (agent i joins a random earlier agent)
/// plus every other pair with probability q, so always connected. Throws for n < 1 or q outside
/// [0, 1].
CommunicationGraph random_connected_graph(std::mt19937_64& rng, int n, double q);

}  // namespace mast::dynamics
