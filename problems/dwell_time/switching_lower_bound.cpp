#include "mast/problems/dwell_time/switching_lower_bound.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "mast/problems/dwell_time/morse_bound.hpp"
#include "mast/solvers/nlp/function_cost.hpp"
#include "mast/solvers/nlp/problem.hpp"
#include "mast/solvers/nlp/solver.hpp"

namespace mast::problems {
namespace {

// Cyclic sequences of length L over m modes, no equal neighbours (cyclically), one per rotation
// class (the lexicographically smallest rotation).
std::vector<std::vector<int>> cyclic_sequences(int m, int length) {
  std::vector<std::vector<int>> out;
  std::vector<int> s(length, 0);
  const auto canonical = [&](const std::vector<int>& v) {
    for (int r = 1; r < length; ++r) {
      std::vector<int> rot(v.begin() + r, v.end());
      rot.insert(rot.end(), v.begin(), v.begin() + r);
      if (rot < v) return false;
    }
    return true;
  };
  while (true) {
    bool ok = true;
    for (int k = 0; k < length && ok; ++k) ok = s[k] != s[(k + 1) % length];
    if (ok && canonical(s)) out.push_back(s);
    int k = length - 1;
    while (k >= 0 && ++s[k] == m) s[k--] = 0;
    if (k < 0) break;
  }
  return out;
}

struct Search {
  const std::vector<Eigen::MatrixXd>* family;
  std::vector<int> sequence;
  double tau = 0;
  long evaluations = 0;
  double best = -1e300;
  std::vector<double> best_durations;

  double log_rho(const Eigen::VectorXd& extra) {
    ++evaluations;
    std::vector<double> d(extra.size());
    for (Eigen::Index k = 0; k < extra.size(); ++k) d[k] = tau + extra(k);
    const double r = monodromy_spectral_radius(*family, sequence, d);
    const double v = std::log(std::max(r, 1e-300));
    if (v > best) best = v, best_durations = d;
    return v;
  }
};

}  // namespace

double monodromy_spectral_radius(const std::vector<Eigen::MatrixXd>& family,
                                 const std::vector<int>& modes, const std::vector<double>& durations) {
  const Eigen::Index n = family.at(0).rows();
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n);
  for (std::size_t k = 0; k < modes.size(); ++k) m = (family.at(modes[k]) * durations.at(k)).exp() * m;
  return m.eigenvalues().cwiseAbs().maxCoeff();
}

SwitchingLowerBound switching_lower_bound(const std::vector<Eigen::MatrixXd>& family,
                                          const SwitchingLowerBoundOptions& o,
                                          const std::vector<std::string>& names) {
  if (family.empty()) throw std::invalid_argument("dwell time: the family has no modes");
  for (std::size_t s = 0; s < family.size(); ++s) {
    const std::string name = s < names.size() && !names[s].empty() ? names[s] : "mode " + std::to_string(s + 1);
    require_hurwitz(family[s], name);
    if (family[s].rows() != family[0].rows())
      throw std::invalid_argument(name + " has size " + std::to_string(family[s].rows()) +
                                  "; every mode must have the size of the first, " +
                                  std::to_string(family[0].rows()));
  }
  SwitchingLowerBound out;
  const int m = static_cast<int>(family.size());
  if (m < 2) return out;  // one mode: no switching, nothing unstable
  const double ceiling = o.tau_max > 0 ? o.tau_max : morse_bound(family, names).dwell_time;
  std::mt19937_64 rng(o.seed);
  // The unstable intervals last found for each sequence, the continuation's starts.
  std::map<std::vector<int>, std::vector<double>> unstable_before;
  // Is there an unstable sequence with every interval >= tau? Returns the best found.
  const auto unstable_at = [&](double tau, SwitchingWitness* w) {
    double best = -1e300;
    for (int length = 2; length <= o.max_length; ++length) {
      for (const auto& seq : cyclic_sequences(m, length)) {
        auto search = std::make_shared<Search>();
        search->family = &family;
        search->sequence = seq;
        search->tau = tau;
        const Eigen::VectorXd lo = Eigen::VectorXd::Zero(length);
        const Eigen::VectorXd hi = Eigen::VectorXd::Constant(length, o.extra_max_factor * std::max(tau, 1e-6));
        const auto solve = [&](const std::string& method, int evals, const Eigen::VectorXd& start) {
          solvers::Problem p;
          p.add_variables({"extra", lo, hi, start});
          p.add_cost(std::make_shared<solvers::FunctionCost>(
              "negative_log_radius", "extra",
              [search](const Eigen::VectorXd& e) { return -search->log_rho(e); }));
          solvers::SolverOptions opts;
          opts.max_evaluations = evals;
          opts.seed = o.seed;
          solvers::make_solver(method, opts)->solve(p);
        };
        // Shortest intervals first (often the worst), then the global search and polishes.
        search->log_rho(lo);
        solve("nlopt-direct", o.global_evaluations, lo);
        Eigen::VectorXd start(length);
        for (int k = 0; k < length; ++k) start(k) = search->best_durations[k] - tau;
        solve("nlopt-bobyqa", o.local_evaluations, start.cwiseMax(lo).cwiseMin(hi));
        std::uniform_real_distribution<double> u(0, 1);
        for (int r = 0; r < o.random_starts; ++r) {
          for (int k = 0; k < length; ++k) start(k) = hi(k) * u(rng);
          solve("nlopt-bobyqa", o.local_evaluations, start);
        }
        // Continuation: the witness of a smaller tau with its intervals raised to tau. Where the
        // unstable region is thin, the global search from scratch can miss what this finds.
        if (const auto it = unstable_before.find(seq); it != unstable_before.end()) {
          for (int k = 0; k < length; ++k) start(k) = std::max(it->second[k] - tau, 0.0);
          solve("nlopt-bobyqa", o.local_evaluations, start.cwiseMin(hi));
        }
        if (search->best > 0) unstable_before[seq] = search->best_durations;
        out.evaluations += search->evaluations;
        if (search->best > best) {
          best = search->best;
          if (w) *w = {seq, search->best_durations, std::exp(search->best)};
        }
      }
    }
    return best > 0;
  };
  const auto start = std::chrono::steady_clock::now();
  // Bisection on tau in (0, ceiling]: find an unstable tau first by halving from the ceiling.
  double lo = 0, hi = ceiling;
  SwitchingWitness w;
  double probe = ceiling / 2;
  for (int k = 0; k < o.probes && !(lo > 0); ++k, probe /= 2) {
    if (unstable_at(probe, &w)) {
      lo = probe;
      out.witness = w;
      out.found = true;
    } else {
      hi = probe;
    }
  }
  if (!out.found) return out;
  // The witness's shortest interval is itself a valid lower bound, often above the probed tau.
  const auto shortest = [](const SwitchingWitness& x) { return *std::min_element(x.durations.begin(), x.durations.end()); };
  lo = std::max(lo, shortest(out.witness));
  if (lo >= hi) hi = std::max(ceiling, lo);
  for (int step = 0; step < 200 && hi - lo > o.relative_tolerance * hi; ++step) {
    if (o.time_limit_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > o.time_limit_s) {
      out.cut_short = true;  // lo is still witnessed
      break;
    }
    const double mid = 0.5 * (lo + hi);
    if (unstable_at(mid, &w)) {
      lo = std::max(mid, shortest(w));
      out.witness = w;
      // A witness at or above hi proves that the search missed there: instability is monotone
      // in tau, so hi goes back to the ceiling rather than ending the bisection at lo.
      if (lo >= hi) hi = std::max(ceiling, lo);
    } else {
      hi = mid;
    }
  }
  out.dwell_time = lo;
  return out;
}

}  // namespace mast::problems
