#pragma once
// Co-simulation of the consensus law (6.1) over a packet network: each agent
// knows its neighbours' positions only from the packets delivered to it, so the protocol, its
// rate and its losses show up in the trajectories and in the time to consensus.
//
// Agent i, per axis, a double integrator p' = v, v' = u_i - gamma v, with
//   centroid:  u_i = (1 / (d_i + 1)) sum_{j in N_i(t)} (q_ij - r_i)
//   laplacian: u_i = sum_{j in N_i(t)} (q_ij - r_i)
// where q_ij is the position carried by the last packet i received from j, N_i(t) the senders
// whose last packet reached i less than neighbour_timeout ago (so the graph the agents use is
// the graph of fresh deliveries), d_i = |N_i(t)|, and r_i is i's own position:
//   hold_own_position = false: r_i = p_i(t), live (an agent knows its own GPS).
//   hold_own_position = true:  r_i = p_i at the reception time of the last packet i received,
//     i.e. the control is recomputed at every arrival and held until the next (zero-order
//     hold). Under IdealExchange (sampled = received = k h, all at once) this is exactly the
//     sampled law of sampled_consensus.hpp, v' = -L p(t_k) - gamma v.
//
// Timing. The network is advanced in windows of `window` s with the positions at the window
// start (payloads and link geometry); each delivery is applied at its exact reception time (the
// integration step is split there), as is each neighbour's expiry. Between events u_i is
// piecewise constant (held own position: integrated exactly) or affine in p_i (live: RK4 with
// steps <= `step`). With max_speed > 0 each velocity is projected onto the disc |v_i| <=
// max_speed after every step (the vehicle's speed limit; nonlinear, so step dependent).
//
// Time to consensus (thesis 6.3.2): the first evaluated time (every step end) after which the
// largest pairwise distance stays <= consensus_radius up to `duration`; NaN if it is above the
// radius at the end.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/dynamics/protocol/packet_network.hpp"

namespace mast::dynamics::protocol {

struct CosimOptions {
  InteractionForm form = InteractionForm::centroid;
  double damping = 1;             // 1/s, gamma of (6.1) (errata 3, docs/errata.md: not "beta")
  double duration = 0;            // s, required > 0
  double step = 0.01;             // s, longest integration step
  double window = 0.02;           // s, network window (positions held over it)
  double neighbour_timeout = 1.0; // s, a neighbour whose last packet is older is dropped
  bool hold_own_position = false; // see the header comment
  double max_speed = 0;           // m/s, 0 = no saturation (thesis virtual units: 5 m/s)
  double consensus_radius = 5;    // m, thesis 6.3.2
  double record_every = 0.1;      // s, sample spacing of the result
};

struct CosimResult {
  std::vector<double> times;                // s, k * record_every, k >= 0, up to duration
  std::vector<Eigen::MatrixX2d> positions;  // m, at each time
  std::vector<double> disagreement;         // m, largest pairwise distance at each time
  double time_to_consensus = NAN;           // s, see the header comment
  Eigen::MatrixX2d final_positions, final_velocities;  // at duration
  Eigen::Vector2d consensus_point{0, 0};    // m, mean of the final positions
  TrafficLog log;                           // the network's, after the run
};

/// Runs the agents from (p0, v0) (agents x 2, m and m/s) at t = 0 over `net`, which must be
/// fresh (its clock at 0). Throws std::invalid_argument naming the field, its value and the
/// limit for bad sizes or options; std::runtime_error for a delivery outside the agents or the
/// window.
CosimResult simulate_consensus_over(PacketNetwork& net, const Eigen::MatrixX2d& p0,
                                    const Eigen::MatrixX2d& v0, const CosimOptions& options);

/// Largest pairwise distance of the rows (m).
double max_pairwise_distance(const Eigen::MatrixX2d& positions);

}  // namespace mast::dynamics::protocol
