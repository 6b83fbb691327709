#pragma once
// The experiment kinds of thesis 6.2-6.3.1 (the TDMA protocol):
//   protocol_setup          Table 6.1: the setup broadcasts and the slot start packet, and the
//                           setup time over seeded runs
//   protocol_timeline       Fig. 6.7: nine frames, every transmission against its slot
//   protocol_efficiency     Tables 6.2-6.3: eta_t and eta_r (6.5)-(6.8, errata 10 of
//                           docs/errata.md) by node count and environment, with their spread
//                           over runs
//   protocol_link_break     Fig. 6.6: node 3 loses nodes 0 and 1 and keeps its slot from
//                           node 2's packets
//   protocol_complete_loss  6.2.2: a deaf node's 15 s of transmitting on its own clock, against
//                           clock drift: the bound guard / 15 s and the collisions past it
//   protocol_tdma_vs_csma   6.2: TDMA's worst outage (one frame per packet lost in a row)
//                           against CSMA/CA's, which grows with the offered load
//   protocol_consensus      consensus (6.1) fed only by delivered packets: the time to
//                           consensus over an ideal exchange, TDMA and CSMA/CA
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind protocol_setup_kind();
ExperimentKind protocol_timeline_kind();
ExperimentKind protocol_efficiency_kind();
ExperimentKind protocol_link_break_kind();
ExperimentKind protocol_complete_loss_kind();
ExperimentKind protocol_tdma_vs_csma_kind();
ExperimentKind protocol_consensus_kind();

}  // namespace mast::experiments
