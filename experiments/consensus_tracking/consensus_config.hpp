#pragma once
// Config pieces shared by the chapter 5 experiment kinds (thesis 5.6): the vehicle constant,
// the sampled loop with its PID hand-off, leader inputs and the leader-follower pair of
// Experiments 1 and 3. Acceleration bounds come from pitch limits through k_theta (errata 12
// of docs/errata.md: 0.1375 m/s^2 per degree, 7 degrees -> 0.9625 m/s^2); they are accelerations,
// never pitch commands (errata 2).
//
// Keys (units in the names):
//   [vehicle]  k_theta_mps2_per_deg
//   [loop]     sample_period_s (0.01), duration_s, handoff (true), handoff_radius_m (0.1),
//              consensus_position_tolerance_m (0.1), consensus_velocity_tolerance_mps (0.1),
//              communication_radius_m (optional: validate the initial tree and (5.8) against it)
//   [loop.pid] kp_per_s2 (12), ki_per_s3 (8), kd_per_s (6): the triple pole at -2 rad/s
//   leader inputs: switch_times_s = [...], accel_mps2 = [...] (one more value than times)
#include <nlohmann/json.hpp>
#include <string>

#include "mast/dynamics/piecewise_constant_input.hpp"
#include "mast/experiments/config/config_table.hpp"
#include "mast/problems/consensus_tracking/sampled_tree_simulation.hpp"

namespace mast::experiments::consensus_tracking {

/// [vehicle] k_theta_mps2_per_deg, in m/s^2 per degree.
double read_k_theta(const ConfigTable& root);

/// The [loop] table (and its optional [loop.pid]) as simulation options; record_every = 1.
problems::SampledTreeOptions read_loop(const ConfigTable& root);
nlohmann::json loop_inputs(const problems::SampledTreeOptions& o);

/// A leader input from `switch_times_s` and `accel_mps2` in table t (constant 0 when both are
/// absent), checked against bound (m/s^2) with the failure reported at the key.
dynamics::PiecewiseConstantInput read_leader_input(const ConfigTable& t, double bound);
nlohmann::json input_json(const dynamics::PiecewiseConstantInput& u);

/// Experiments 1 and 3: [leader] and [follower] on one axis.
//   [leader]   pitch_limit_deg, initial_m, initial_velocity_mps (0), switch_times_s, accel_mps2
//   [follower] pitch_limit_deg, initial_m, initial_velocity_mps (0), offset_m
struct PairConfig {
  double k_theta = 0;             // m/s^2 per degree
  double leader_pitch_deg = 0, follower_pitch_deg = 0;
  problems::AxisState leader, follower;
  double offset = 0;              // m
  dynamics::PiecewiseConstantInput leader_input;
  problems::SampledTreeOptions loop;

  double leader_bound() const { return k_theta * leader_pitch_deg; }      // beta_0, m/s^2
  double follower_bound() const { return k_theta * follower_pitch_deg; }  // beta_1, m/s^2
  problems::SampledTreeSetup setup() const;
  nlohmann::json inputs() const;
};

PairConfig read_pair(const ConfigTable& root);

}  // namespace mast::experiments::consensus_tracking
