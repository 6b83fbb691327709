#pragma once
// Homogeneous polynomials of degree 2N in x in R^n through the square-matrix representation
// (Chesi, Garulli, Tesi and Vicino, "Homogeneous Polynomial Forms for Robustness Analysis of
// Uncertain Systems", 2009): v(x) = x^{[N]}' P x^{[N]}, with x^{[N]} the power vector of degree N.
//
// The power vector has one entry per monomial x^a = x_1^a_1 ... x_n^a_n with |a| = N, scaled by
// the square root of the multinomial coefficient c_a = N! / (a_1! ... a_n!):
//   x^{[N]}_a = sqrt(c_a) x^a,   so that   ||x^{[N]}||^2 = sum_a c_a x^{2a} = ||x||^{2N}.
// The scaling keeps P's entries of one order of magnitude: with plain monomials the entries of a
// degree-8 representation of ||x||^8 range over c_a, from 1 to 70 in two variables.
//
// Monomials are ordered lexicographically from the highest power of x_1: for n = 2, N = 2 the
// order is x_1^2, x_1 x_2, x_2^2. Entry k of exponents() is the exponent vector of x^{[N]}_k.
//
// Linear maps lift exactly: for y = E x, y^{[N]} = E^{[N]} x^{[N]} (lift()); for x' = A x,
// d/dt x^{[N]} = A^{#} x^{[N]} (extended_matrix()), so that exp(A t)^{[N]} = exp(A^{#} t). The
// representation of a polynomial is not unique: x^{[N]}' L x^{[N]} = 0 for every L in a linear
// space of symmetric matrices (the slack matrices, slack_basis()), of dimension
// d(d+1)/2 - C(n+2N-1, 2N), which is what makes the representation a tool: v(x) < 0 for all x ≠ 0
// whenever M + L ≺ 0 for some slack L.
//
// The functions are templates on the scalar so that the certificate checker computes the same
// lifts in interval arithmetic; weights come in as scalars for the same reason (sqrt(c_a) is
// irrational in general).
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mast::problems {

class PowerVector {
 public:
  /// Throws std::invalid_argument unless n >= 1 and N >= 1, and for more than 5000 entries.
  PowerVector(int n, int half_degree);

  int variables() const { return n_; }
  int half_degree() const { return degree_; }
  int size() const { return static_cast<int>(exponents_.size()); }
  const std::vector<std::vector<int>>& exponents() const { return exponents_; }
  /// c_a = N! / prod a_k!, exact (N and n are small enough that it fits in 64 bits).
  const std::vector<std::uint64_t>& multinomials() const { return multinomials_; }
  /// sqrt(c_a) in double precision.
  const std::vector<double>& weights() const { return weights_; }
  /// Index of the exponent vector a (|a| = N), or -1.
  int index(const std::vector<int>& a) const;

  /// Pairs (a, b), a <= b, of entries of x^{[N]} grouped by the monomial x^{a+b} of degree 2N
  /// they multiply into, one group per monomial (in the order of the monomials of degree 2N).
  const std::vector<std::vector<std::pair<int, int>>>& product_groups() const { return groups_; }

 private:
  int n_, degree_;
  std::vector<std::vector<int>> exponents_;
  std::vector<std::uint64_t> multinomials_;
  std::vector<double> weights_;
  std::map<std::vector<int>, int> index_;
  std::vector<std::vector<std::pair<int, int>>> groups_;
};

/// Exponent vectors of degree `degree` in n variables, in the order PowerVector uses.
std::vector<std::vector<int>> monomial_exponents(int n, int degree);

/// C(n + N - 1, N): the length of the power vector.
std::uint64_t power_vector_size(int n, int half_degree);

/// A basis of the slack matrices: symmetric L with x^{[N]}' L x^{[N]} = 0 identically. For each
/// monomial x^g of degree 2N whose group has pairs p_0, p_1, ..., the basis holds, for k >= 1,
/// the matrix with 1/(m_k w_k) at p_k and -1/(m_0 w_0) at p_0 (both triangles), where w is the
/// product of the two weights and m = 1 on the diagonal, 2 off it. Sparse and explicit: the
/// basis is exact up to the rounding of the weights.
std::vector<Eigen::MatrixXd> slack_basis(const PowerVector& v);

/// The coefficient of x^g in x^{[N]}' L x^{[N]} for each monomial of degree 2N (the order of
/// product_groups()), given the weights w_a = sqrt(c_a) as scalars. Zero for a slack matrix.
template <class Scalar>
std::vector<Scalar> represented_coefficients(const PowerVector& v, const Eigen::Matrix<Scalar, -1, -1>& l,
                                             const std::vector<Scalar>& w) {
  std::vector<Scalar> out;
  out.reserve(v.product_groups().size());
  for (const auto& group : v.product_groups()) {
    Scalar c(0);
    for (const auto& [a, b] : group) {
      if (a == b) c += w[a] * w[a] * l(a, a);
      else c += w[a] * w[b] * (l(a, b) + l(b, a));
    }
    out.push_back(c);
  }
  return out;
}

/// E^{[N]}: (E x)^{[N]} = E^{[N]} x^{[N]}. Entry (a, b) is w_a q_ab / w_b, where q_ab is the
/// coefficient of x^b in prod_k (E_k x)^{a_k} (E_k the k-th row of E).
template <class Scalar>
Eigen::Matrix<Scalar, -1, -1> lift(const PowerVector& v, const Eigen::Matrix<Scalar, -1, -1>& e,
                                   const std::vector<Scalar>& w) {
  const int n = v.variables();
  if (e.rows() != n || e.cols() != n)
    throw std::invalid_argument("power vector lift: matrix is " + std::to_string(e.rows()) + "x" +
                                std::to_string(e.cols()) + ", the power vector has " + std::to_string(n) + " variables");
  const int d = v.size();
  Eigen::Matrix<Scalar, -1, -1> out(d, d);
  for (int a = 0; a < d; ++a) {
    // Expand prod_k (E_k x)^{a_k} one linear factor at a time; a polynomial is a map from
    // exponent vector to coefficient.
    std::map<std::vector<int>, Scalar> poly{{std::vector<int>(n, 0), Scalar(1)}};
    for (int k = 0; k < n; ++k) {
      for (int rep = 0; rep < v.exponents()[a][k]; ++rep) {
        std::map<std::vector<int>, Scalar> next;
        for (const auto& [mono, c] : poly) {
          for (int l = 0; l < n; ++l) {
            std::vector<int> m = mono;
            ++m[l];
            auto it = next.find(m);
            if (it == next.end()) next.emplace(std::move(m), c * e(k, l));
            else it->second += c * e(k, l);
          }
        }
        poly = std::move(next);
      }
    }
    for (int b = 0; b < d; ++b) {
      const auto it = poly.find(v.exponents()[b]);
      out(a, b) = it == poly.end() ? Scalar(0) : Scalar(w[a] * it->second / w[b]);
    }
  }
  return out;
}

/// A^{#}: d/dt x^{[N]} = A^{#} x^{[N]} along x' = A x. Entry (a, b) sums w_a a_k A_kl / w_b over
/// the (k, l) with b = a - e_k + e_l.
template <class Scalar>
Eigen::Matrix<Scalar, -1, -1> extended_matrix(const PowerVector& v, const Eigen::Matrix<Scalar, -1, -1>& a,
                                              const std::vector<Scalar>& w) {
  const int n = v.variables();
  if (a.rows() != n || a.cols() != n)
    throw std::invalid_argument("power vector extended matrix: matrix is " + std::to_string(a.rows()) + "x" +
                                std::to_string(a.cols()) + ", the power vector has " + std::to_string(n) +
                                " variables");
  const int d = v.size();
  Eigen::Matrix<Scalar, -1, -1> out = Eigen::Matrix<Scalar, -1, -1>::Constant(d, d, Scalar(0));
  for (int r = 0; r < d; ++r) {
    const auto& alpha = v.exponents()[r];
    for (int k = 0; k < n; ++k) {
      if (alpha[k] == 0) continue;
      for (int l = 0; l < n; ++l) {
        std::vector<int> beta = alpha;
        --beta[k];
        ++beta[l];
        const int c = v.index(beta);
        out(r, c) += w[r] * Scalar(alpha[k]) * a(k, l) / w[c];
      }
    }
  }
  return out;
}

/// x^{[N]} of a point x.
Eigen::VectorXd power_of(const PowerVector& v, const Eigen::VectorXd& x);

/// The double-precision lifts, with the weights of v.
Eigen::MatrixXd lift(const PowerVector& v, const Eigen::MatrixXd& e);
Eigen::MatrixXd extended_matrix(const PowerVector& v, const Eigen::MatrixXd& a);

}  // namespace mast::problems
