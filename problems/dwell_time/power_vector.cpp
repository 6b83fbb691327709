#include "mast/problems/dwell_time/power_vector.hpp"

#include <cmath>

namespace mast::problems {
namespace {

void append_exponents(int n, int k, int left, std::vector<int>& current, std::vector<std::vector<int>>& out) {
  if (k == n - 1) {
    current[k] = left;
    out.push_back(current);
    return;
  }
  for (int e = left; e >= 0; --e) {
    current[k] = e;
    append_exponents(n, k + 1, left - e, current, out);
  }
}

std::uint64_t multinomial(const std::vector<int>& a) {
  // Product of binomials C(a_1 + ... + a_k, a_k): exact in integers at every step.
  std::uint64_t out = 1;
  int total = 0;
  for (int e : a) {
    for (int j = 1; j <= e; ++j) {
      ++total;
      out = out * static_cast<std::uint64_t>(total) / static_cast<std::uint64_t>(j);
    }
  }
  return out;
}

}  // namespace

std::vector<std::vector<int>> monomial_exponents(int n, int degree) {
  std::vector<std::vector<int>> out;
  std::vector<int> current(static_cast<std::size_t>(n), 0);
  append_exponents(n, 0, degree, current, out);
  return out;
}

std::uint64_t power_vector_size(int n, int half_degree) {
  // C(n + N - 1, N), computed as a product of exact binomial steps.
  std::uint64_t out = 1;
  for (int j = 1; j <= half_degree; ++j) out = out * static_cast<std::uint64_t>(n - 1 + j) / static_cast<std::uint64_t>(j);
  return out;
}

PowerVector::PowerVector(int n, int half_degree) : n_(n), degree_(half_degree) {
  if (n < 1 || half_degree < 1)
    throw std::invalid_argument("power vector: need n >= 1 variables and half degree N >= 1, got n = " +
                                std::to_string(n) + ", N = " + std::to_string(half_degree));
  if (power_vector_size(n, half_degree) > 5000)
    throw std::invalid_argument("power vector: n = " + std::to_string(n) + ", N = " + std::to_string(half_degree) +
                                " has " + std::to_string(power_vector_size(n, half_degree)) +
                                " monomials, above the limit of 5000");
  exponents_ = monomial_exponents(n, half_degree);
  for (std::size_t k = 0; k < exponents_.size(); ++k) {
    multinomials_.push_back(multinomial(exponents_[k]));
    weights_.push_back(std::sqrt(static_cast<double>(multinomials_.back())));
    index_.emplace(exponents_[k], static_cast<int>(k));
  }
  const auto doubled = monomial_exponents(n, 2 * half_degree);
  std::map<std::vector<int>, std::size_t> group_of;
  for (std::size_t g = 0; g < doubled.size(); ++g) group_of.emplace(doubled[g], g);
  groups_.resize(doubled.size());
  const int d = size();
  for (int a = 0; a < d; ++a) {
    for (int b = a; b < d; ++b) {
      std::vector<int> sum(static_cast<std::size_t>(n));
      for (int k = 0; k < n; ++k) sum[k] = exponents_[a][k] + exponents_[b][k];
      groups_[group_of.at(sum)].emplace_back(a, b);
    }
  }
}

int PowerVector::index(const std::vector<int>& a) const {
  const auto it = index_.find(a);
  return it == index_.end() ? -1 : it->second;
}

std::vector<Eigen::MatrixXd> slack_basis(const PowerVector& v) {
  const int d = v.size();
  std::vector<Eigen::MatrixXd> out;
  const auto& w = v.weights();
  const auto set = [&](Eigen::MatrixXd& l, std::pair<int, int> p, double value) {
    const double m = p.first == p.second ? 1 : 2;
    l(p.first, p.second) = value / (m * w[p.first] * w[p.second]);
    l(p.second, p.first) = l(p.first, p.second);
  };
  for (const auto& group : v.product_groups()) {
    for (std::size_t k = 1; k < group.size(); ++k) {
      Eigen::MatrixXd l = Eigen::MatrixXd::Zero(d, d);
      set(l, group[k], 1);
      set(l, group[0], -1);
      out.push_back(std::move(l));
    }
  }
  return out;
}

Eigen::VectorXd power_of(const PowerVector& v, const Eigen::VectorXd& x) {
  if (x.size() != v.variables())
    throw std::invalid_argument("power vector: point has " + std::to_string(x.size()) + " entries, need " +
                                std::to_string(v.variables()));
  Eigen::VectorXd out(v.size());
  for (int a = 0; a < v.size(); ++a) {
    double m = v.weights()[a];
    for (int k = 0; k < v.variables(); ++k) m *= std::pow(x(k), v.exponents()[a][k]);
    out(a) = m;
  }
  return out;
}

Eigen::MatrixXd lift(const PowerVector& v, const Eigen::MatrixXd& e) { return lift<double>(v, e, v.weights()); }

Eigen::MatrixXd extended_matrix(const PowerVector& v, const Eigen::MatrixXd& a) {
  return extended_matrix<double>(v, a, v.weights());
}

}  // namespace mast::problems
