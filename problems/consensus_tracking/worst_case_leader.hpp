#pragma once
// The worst-case leader, found numerically (to verify the min-max claim rather than trust it):
// maximise the capture time of one link, or the consensus time of the whole tree, over leader
// inputs |u_0| <= beta_0, with the closed-form law (5.5)-(5.6) in the loop, simulated exactly by
// simulate_tree_exact. Two parameterisations, each searched globally then polished:
//   1. bang-bang, u_0 = +-beta_0 with `switches` free switch times (given as non-negative
//      segment lengths; a zero length removes a switch), for each first sign: a global NLopt
//      method (DIRECT by default) over the low-dimensional box, then BOBYQA;
//   2. piecewise constant on `pieces` equal intervals of [0, H] with any values in
//      [-beta_0, beta_0] (the last value holds after H): the same global method, then BOBYQA
//      from the best point found so far (projected on the grid) and from seeded random inputs.
// The capture time is discontinuous in the input (an arc that just misses the near branch of the
// switching curve overshoots to the far one), so a local method alone stalls; both global
// searches are needed (measured: the grid alone fell short of the worst case in 10 of 300
// links). Nothing from the closed-form worst case enters the search.
//
// The horizon H starts at twice the time under u_0 = 0 and doubles while the best input's
// capture happens beyond 90 % of H, so the search is not cut short.
#include <string>
#include <vector>

#include "mast/dynamics/piecewise_constant_input.hpp"
#include "mast/problems/consensus_tracking/pursuit_tree.hpp"
#include "mast/solvers/nlp/result.hpp"

namespace mast::problems {

struct WorstCaseLeaderSpec {
  int target_follower = -1;   // -1: the consensus time of the tree; else that link's capture time
  int switches = 4;           // switch times of the bang-bang parameterisation
  int pieces = 12;            // intervals of the piecewise-constant parameterisation
  std::string global_method = "nlopt-direct";
  std::string local_method = "nlopt-bobyqa";
  int global_evaluations = 1500;  // per global search (three of them: two signs, one grid)
  int local_evaluations = 600;    // per polish
  int random_starts = 3;      // extra local solves from seeded random inputs
  unsigned seed = 1;
  int max_horizon_doublings = 4;
};

struct WorstCaseLeaderResult {
  double worst_time = 0;                     // s, the largest capture/consensus time found
  dynamics::PiecewiseConstantInput input;    // the leader input that produced it
  double horizon_s = 0;                      // H of the final search
  long evaluations = 0;                      // simulations run
  std::vector<solvers::Result> solves;           // every solve, for status reporting
};

/// Throws std::invalid_argument for a bad tree or states, an unknown follower, pieces < 1, switches < 0 or a
/// leader with beta_0 = 0 (nothing to search). Solver failures show in `solves`; the best point
/// any solve evaluated is kept.
WorstCaseLeaderResult worst_case_leader(const PursuitTree& tree, const std::vector<AxisState>& states,
                                        const WorstCaseLeaderSpec& spec = {});

}  // namespace mast::problems
