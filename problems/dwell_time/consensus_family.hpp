#pragma once
// The switching family of consensus (6.1) over a set of communication graphs: one disagreement
// mode per graph, for one axis (the axes decouple and share the graph, so one axis certifies
// both).
//
// Coordinates: z = Q' p, w = Q' v with Q (n x (n-1)) an orthonormal basis of the complement of
// the consensus direction 1, the same for every graph. Because L 1 = 0 for both interaction
// forms, the part of the state along 1 never feeds back into z, and
//   [z; w]' = [[0, I], [-Q' L Q, -gamma I]] [z; w],
// the quotient dynamics, with the eigenvalues of (6.4) (those of (6.2) without the pair of mu =
// 0). Unlike the thesis's p_1 - p_i coordinates, ||[z; w]|| is the Euclidean distance of the
// state from consensus, and it is one norm for every graph, which a dwell-time bound needs.
// For the Laplacian form Q' L Q is symmetric, = U diag(mu) U', so each mode is orthogonally
// similar to blocks [[0, 1], [-mu, -gamma]], one per nonzero eigenvalue mu of L: kept in the
// family so per-mode bounds cost O(n) 2x2 problems.
#include <string>
#include <vector>

#include "mast/dynamics/consensus/consensus_network.hpp"
#include "mast/problems/dwell_time/mode_family.hpp"

namespace mast::problems {

/// An orthonormal basis (n x (n-1)) of the vectors orthogonal to 1; n >= 2.
Eigen::MatrixXd disagreement_basis(int n);

/// One mode per graph. Throws std::invalid_argument for gamma <= 0, graphs of different sizes or
/// of fewer than 2 agents, or a graph that is not connected (its mode is then not Hurwitz; the
/// message names the graph).
ModeFamily consensus_family(const std::vector<dynamics::CommunicationGraph>& graphs,
                            dynamics::InteractionForm form, double damping,
                            std::vector<std::string> names = {});

}  // namespace mast::problems
