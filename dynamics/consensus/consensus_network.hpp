#pragma once
// The position-only consensus law of thesis 6.1 for n double-integrator agents, per axis:
//   f_i = sum_j a_ij (p_j - p_i) - gamma v_i                                     (6.1)
// with gamma > 0 the velocity DAMPING gain (the thesis calls it beta; errata 3 of docs/errata.md:
// beta is an input bound elsewhere). Closed loop per axis, state [p; v] (6.2):
//   alpha = [[0, I], [-L, -gamma I]].
// Two interaction forms:
//   laplacian:  L = D - A of the undirected graph (the thesis's analysis);
//   centroid:   "move towards the centroid of my neighbours and me" (the thesis's experiments):
//               f_i = (1 / (d_i + 1)) sum_{j in N_i} (p_j - p_i) - gamma v_i, i.e.
//               L = (D + I)^{-1} (D - A), row-normalised and not symmetric.
//
// Predictions, with the errata:
//   eigenvalues (6.3), errata 5: for each eigenvalue mu of L, lambda = (-gamma +- sqrt(gamma^2 -
//     4 mu)) / 2; complex with real part -gamma / 2 when gamma^2 < 4 mu. For a connected graph
//     every eigenvalue but one simple zero has a negative real part (not "negative real").
//   consensus point (Theorem 4), errata 6: with w the left null vector of L normalised to sum 1
//     (w = 1/n for the Laplacian, w_i ~ d_i + 1 for the centroid form), every agent converges to
//     sum_i w_i (p_i(0) + v_i(0) / gamma), and every velocity to 0. For the Laplacian this is
//     mean(p(0)) + mean(v(0)) / gamma.
//   disagreement form (6.4): p~ = [p_1 - p_2, ..., p_1 - p_n], v~ likewise, with
//     alpha~ = [[0, I], [T L S, -gamma I]], T = [1, -I] ((n-1) x n), S = [0; I] (n x (n-1));
//     its eigenvalues are those of alpha without the pair (0, -gamma) of mu = 0.
#include <Eigen/Core>
#include <complex>
#include <vector>

#include "mast/dynamics/graphs/communication_graph.hpp"

namespace mast::dynamics {

enum class InteractionForm { laplacian, centroid };

/// L of the form for an undirected graph (n x n). Throws std::invalid_argument for a malformed
/// graph (see graph validation in communication_graph.hpp).
Eigen::MatrixXd interaction_matrix(const CommunicationGraph& graph, InteractionForm form);

/// alpha of (6.2) for one axis: [[0, I], [-L, -gamma I]] (2n x 2n). Throws for gamma <= 0.
Eigen::MatrixXd consensus_closed_loop(const Eigen::MatrixXd& L, double damping);

/// alpha~ of (6.4) for one axis (2(n-1) x 2(n-1)). Throws for n < 2 or gamma <= 0.
Eigen::MatrixXd disagreement_closed_loop(const Eigen::MatrixXd& L, double damping);

/// (6.3) with errata 5: the 2n eigenvalues predicted from the eigenvalues of L.
std::vector<std::complex<double>> predicted_eigenvalues(const Eigen::MatrixXd& L, double damping);

/// Theorem 4 with errata 6: the common limit of the positions of one axis.
double consensus_point(const Eigen::MatrixXd& L, const Eigen::VectorXd& p0,
                       const Eigen::VectorXd& v0, double damping);

/// The left null vector of L normalised to sum 1 (the weights of the consensus point). Throws
/// std::invalid_argument when zero is not a simple eigenvalue (the graph is not connected).
Eigen::VectorXd consensus_weights(const Eigen::MatrixXd& L);

}  // namespace mast::dynamics
