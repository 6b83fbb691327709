#include "mast/experiments/registry/shipped_kinds.hpp"

#include "mast/experiments/consensus/consensus_ch6_kinds.hpp"
#include "mast/experiments/consensus_tracking/consensus_kinds.hpp"
#include "mast/experiments/protocol/protocol_kinds.hpp"
#include "mast/experiments/quadrotor/approximation_experiment.hpp"
#include "mast/experiments/quadrotor/k_theta_identification_experiment.hpp"
#include "mast/experiments/quadrotor/k_theta_tuning_experiment.hpp"
#include "mast/experiments/quadrotor/sampling_limit_experiment.hpp"
#include "mast/experiments/time_optimal/grid_experiment.hpp"
#include "mast/experiments/traffic/traffic_kinds.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_kinds.hpp"

namespace mast::experiments {

const ExperimentKinds& shipped_experiment_kinds() {
  static const ExperimentKinds kinds = {time_optimal_grid_kind(),
      consensus_pair_kind(), consensus_formation_kind(), consensus_sampling_kind(), quadrotor_approximation_kind(),
      k_theta_identification_kind(), k_theta_tuning_kind(),
      quadrotor_sampling_limit_kind(), consensus_exchange_rate_kind(), consensus_static_graphs_kind(),
      consensus_range_switching_kind(), traffic_lane_less_kind(), traffic_fit_kind(), traffic_fit_batch_kind(), traffic_fit_sumo_kind(),
      traffic_identifiability_kind(), protocol_setup_kind(), protocol_timeline_kind(),
      protocol_efficiency_kind(), protocol_link_break_kind(), protocol_complete_loss_kind(),
      protocol_tdma_vs_csma_kind(), protocol_consensus_kind()};
  return kinds;
}

}  // namespace mast::experiments
