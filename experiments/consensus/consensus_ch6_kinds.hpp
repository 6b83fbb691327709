#pragma once
// The experiment kinds of thesis chapter 6.3 (cooperative control experiments):
//   consensus_exchange_rate     Experiment 5: data-exchange rates 3 Hz .. 0.1 Hz, the spectral
//                               radius of the exact sampled loop, the critical rate, simulations
//   consensus_static_graphs     Experiment 2, Tables 6.4-6.5: path and complete graphs, the
//                               consensus point of Theorem 4 (errata 6, docs/errata.md)
//                               against the simulation
//   consensus_range_switching   Experiment 3, Table 6.6, Fig. 6.13: the 50 m range graph, its
//                               switches, dwell times, the consensus-point kink and a Theorem 5
//                               dwell-time certificate of the visited graphs
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind consensus_exchange_rate_kind();
ExperimentKind consensus_static_graphs_kind();
ExperimentKind consensus_range_switching_kind();

}  // namespace mast::experiments
