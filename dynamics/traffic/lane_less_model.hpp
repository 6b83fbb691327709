#pragma once
// The lane-less traffic models, written once (thesis 7.3, 8.2), templated on the
// scalar so that the simulation, the identification NLP (AutoDiffScalar) and the tests share it.
//
// For a modelled vehicle i with Y neighbours N_i^y and X neighbours N_i^x (influence_graphs):
//   y_i'' = sum_{j in N_i^y} w_ij (k_y (y_j - y_i) + b_y (v_yj - v_yi)) - k_y (g_y + k~ v_yi)
//           - m |v_xi|
//   x_i'' = sum_{j in N_i^x} w_ij (k_x (x_j - x_i) + b_x (v_xj - v_xi))
// This is the matrix form (7.2) (errata 7 of docs/errata.md: (7.1) garbles the signs; at rest
// each vehicle sits g_y + k~ v_y0 behind the weighted average of its neighbours), (7.4), the
// coupled model (7.5) with m > 0, and the switched heterogeneous model (8.2) with k~ = 0,
// neighbours from M and M-bar and the clean gap term -k_y g_y (errata 8). Every Y weight sum
// is 1, so the gap term is -k_y g_y once per vehicle. Neighbour kPseudoLeader is a_0^y
// (y = leader_y, v = v_y0); kLeftEdge / kRightEdge are the road edges (x = 0 / width, v = 0).
// A free vehicle (no path from a_0^y, FreeVehicles::preferred_speed) has no Y neighbours and
// y_i'' = b_y (v_y0 - v_yi) - m |v_xi|.
//
// State of the modelled vehicles, in the order of `modelled`: s[4r..4r+3] = (x, y, v_x, v_y).
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "mast/dynamics/traffic/influence_graphs.hpp"
#include "mast/dynamics/traffic/traffic_scene.hpp"

namespace mast::dynamics::traffic {

template <class Scalar>
struct LaneLessGains {
  Scalar k_y = 1;      // 1/s^2, spacing gain along the road
  Scalar b_y = 1.5;    // 1/s, relative-speed gain along the road
  Scalar g_y = 5;      // m, spacing at standstill (centre to centre)
  Scalar k_tilde = 0;  // s, time headway k~ (7.1): target spacing g_y + k~ v
  Scalar k_x = 1;      // 1/s^2, lateral spacing gain
  Scalar b_x = 1.5;    // 1/s, lateral relative-speed gain
  Scalar m = 0;        // 1/s, slow-down per unit |v_x| of (7.5)
  Scalar v_y0 = 10;    // m/s, preferred speed (velocity of a_0^y)
  // m/s, eps of the smooth |v_x| ~ sqrt(v_x^2 + eps^2) - eps in the m term; 0 is the exact |v_x|
  // of (7.5). Gradient-based identification needs eps > 0: the kink of |v_x| at 0 stalls it.
  double vx_smoothing = 0;
};

/// Where the current state of every vehicle id lives: row_of[id] >= 0 is its index r in the
/// modelled state; -1 means unmodelled, read from others[id] (x, y, vx, vy at the same time).
struct LaneLessFrame {
  const InfluenceGraphs* graphs = nullptr;
  const std::vector<int>* modelled = nullptr;
  const std::vector<int>* row_of = nullptr;
  const std::vector<Vehicle>* others = nullptr;
  double road_width = 12;
};

/// The weight w_ij the graph stores (the simulation's weights).
struct StoredWeight {
  double operator()(EdgeList, int /*i*/, std::size_t /*k*/, const Influence& e) const {
    return e.weight;
  }
};

/// Rows [r0, r1) of the modelled vehicles of ds = f(s): entries 4 r0 .. 4 r1 - 1 of ds, each
/// from s alone, so disjoint row ranges can be filled by different threads.
template <class Scalar, class State, class Out, class Weight = StoredWeight>
void lane_less_rhs_rows(const LaneLessFrame& f, const LaneLessGains<Scalar>& p,
                        const Scalar& leader_y, const State& s, Out& ds, Eigen::Index r0,
                        Eigen::Index r1, Weight weight = {}) {
  using std::abs;
  const std::vector<int>& modelled = *f.modelled;
  for (Eigen::Index r = r0; r < r1; ++r) {
    const int id = modelled[static_cast<std::size_t>(r)];
    const Scalar& x = s(4 * r), y = s(4 * r + 1), vx = s(4 * r + 2), vy = s(4 * r + 3);
    ds(4 * r) = vx;
    ds(4 * r + 1) = vy;
    Scalar ax(0), ay(0);
    for (const EdgeList list : {EdgeList::left, EdgeList::right}) {
      const auto& edges = (list == EdgeList::left ? f.graphs->left : f.graphs->right)[static_cast<std::size_t>(id)];
      for (std::size_t q = 0; q < edges.size(); ++q) {
        const Influence& e = edges[q];
        const auto& w = weight(list, id, q, e);
        if (e.from == kLeftEdge) {
          ax += w * (p.k_x * (Scalar(0) - x) - p.b_x * vx);
        } else if (e.from == kRightEdge) {
          ax += w * (p.k_x * (Scalar(f.road_width) - x) - p.b_x * vx);
        } else {
          const int row = (*f.row_of)[static_cast<std::size_t>(e.from)];
          if (row >= 0) {
            ax += w * (p.k_x * (s(4 * row) - x) + p.b_x * (s(4 * row + 2) - vx));
          } else {
            const Vehicle& o = (*f.others)[static_cast<std::size_t>(e.from)];
            ax += w * (p.k_x * (o.x - x) + p.b_x * (o.vx - vx));
          }
        }
      }
    }
    const auto& ny = f.graphs->y[static_cast<std::size_t>(id)];
    if (ny.empty()) {  // free vehicle: the preferred speed only
      ay = p.b_y * (p.v_y0 - vy);
    } else {
      for (std::size_t q = 0; q < ny.size(); ++q) {
        const Influence& e = ny[q];
        const auto& w = weight(EdgeList::y, id, q, e);
        if (e.from == kPseudoLeader) {
          ay += w * (p.k_y * (leader_y - y) + p.b_y * (p.v_y0 - vy));
        } else {
          const int row = (*f.row_of)[static_cast<std::size_t>(e.from)];
          if (row >= 0) {
            ay += w * (p.k_y * (s(4 * row + 1) - y) + p.b_y * (s(4 * row + 3) - vy));
          } else {
            const Vehicle& o = (*f.others)[static_cast<std::size_t>(e.from)];
            ay += w * (p.k_y * (o.y - y) + p.b_y * (o.vy - vy));
          }
        }
      }
      ay -= p.k_y * (p.g_y + p.k_tilde * vy);
    }
    if (p.vx_smoothing > 0) {
      using std::sqrt;
      ay -= p.m * (sqrt(vx * vx + p.vx_smoothing * p.vx_smoothing) - p.vx_smoothing);
    } else {
      ay -= p.m * abs(vx);
    }
    ds(4 * r + 2) = ax;
    ds(4 * r + 3) = ay;
  }
}

/// ds = f(s) for the modelled vehicles, with the pseudo-leader at leader_y; ds must have the
/// size of s (no allocation, for the simulation's stages). `weight(list, i, k, e)` gives the
/// weight of the k-th edge e of vehicle i's list: the stored one, or one that depends on
/// parameters (the identification's weight exponent) as a Scalar.
template <class Scalar, class State, class Out, class Weight = StoredWeight>
void lane_less_rhs_into(const LaneLessFrame& f, const LaneLessGains<Scalar>& p,
                        const Scalar& leader_y, const State& s, Out& ds, Weight weight = {}) {
  lane_less_rhs_rows(f, p, leader_y, s, ds, 0, static_cast<Eigen::Index>(f.modelled->size()), weight);
}

/// s' = f(s) for the modelled vehicles, with the pseudo-leader at leader_y.
template <class Scalar, class State>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> lane_less_rhs(const LaneLessFrame& f,
                                                       const LaneLessGains<Scalar>& p,
                                                       const Scalar& leader_y, const State& s) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> ds(s.size());
  lane_less_rhs_into(f, p, leader_y, s, ds);
  return ds;
}

/// Gamma-tilde of (8.3) for one graph: the longitudinal disagreement dynamics of the modelled
/// vehicles relative to a_0^y, [0 I; -k_y (L~ + D~) -b_y (L~ + D~) - k_y k~ I] (2k x 2k), with
/// L~ the Laplacian without a_0^y's row and column and D~ the weight given to unmodelled
/// vehicles. Hurwitz whenever every vehicle has a path from a_0^y (the proof of Theorem 12).
Eigen::MatrixXd longitudinal_disagreement_matrix(const InfluenceGraphs& g,
                                                 const std::vector<int>& modelled,
                                                 const LaneLessGains<double>& p);

}  // namespace mast::dynamics::traffic
