#pragma once
// The experiment kinds of thesis chapter 5 (min-max time consensus tracking, 5.6):
//   consensus_pair_phase_plane   Experiment 1, Fig. 5.3-5.4: one leader, one follower; the
//                                difference trajectory over the switching curve, ideal and sampled
//   consensus_formation          Experiment 2, Tables 5.1-5.3: four agents on graphs 1 and 2
//   consensus_sampling_sweep     Experiment 3, Table 5.4: the effect of the sampling period
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind consensus_pair_kind();
ExperimentKind consensus_formation_kind();
ExperimentKind consensus_sampling_kind();

}  // namespace mast::experiments
