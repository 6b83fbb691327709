#include "mast/fitting/traffic/idm_fit.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>


namespace mast::fitting {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Sums {
  int rows = 0, gap_rows = 0;
  double position2 = 0, gap2 = 0, observed_gap2 = 0;
  void add(const problems::FollowerCase& c, const Eigen::VectorXd& y) {
    if (y.size() != static_cast<Eigen::Index>(c.size()))
      throw std::invalid_argument("follower case '" + c.name + "': prediction has " +
                                  std::to_string(y.size()) + " rows, the case " +
                                  std::to_string(c.size()));
    const double half = 0.5 * (c.length + c.leader_length);
    for (std::size_t i = 1; i < c.size(); ++i) {
      const double e = y(static_cast<Eigen::Index>(i)) - c.y[i];
      ++rows;
      position2 += e * e;
      if (c.has_leader(i)) {
        const double s_obs = c.observed_gap(i);
        const double s_sim = c.leader_y[i] - half - y(static_cast<Eigen::Index>(i));
        ++gap_rows;
        gap2 += (s_sim - s_obs) * (s_sim - s_obs);
        observed_gap2 += s_obs * s_obs;
      }
    }
  }
  TrajectoryErrors errors(std::string name) const {
    TrajectoryErrors e;
    e.name = std::move(name);
    e.rows = rows;
    e.gap_rows = gap_rows;
    e.rms_position = rows > 0 ? std::sqrt(position2 / rows) : kNaN;
    e.rms_gap = gap_rows > 0 ? std::sqrt(gap2 / gap_rows) : kNaN;
    e.relative_gap_error = gap_rows > 0 && observed_gap2 > 0 ? std::sqrt(gap2 / observed_gap2) : kNaN;
    return e;
  }
};

// Uniform in [0, 1) from the top 53 bits: the same numbers on every standard library.
double uniform01(std::uint64_t& state) {
  // splitmix64
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace

TrajectoryErrors trajectory_errors(const problems::FollowerCase& c, const Eigen::VectorXd& y) {
  Sums s;
  s.add(c, y);
  return s.errors(c.name);
}

TrajectoryErrors pooled_errors(const std::vector<problems::FollowerCase>& cases,
                               const std::vector<Eigen::VectorXd>& y) {
  if (y.size() != cases.size())
    throw std::invalid_argument("pooled_errors: " + std::to_string(y.size()) + " predictions for " +
                                std::to_string(cases.size()) + " cases");
  Sums s;
  for (std::size_t k = 0; k < cases.size(); ++k) s.add(cases[k], y[k]);
  return s.errors("all");
}

FollowerPrediction constant_velocity_prediction(const problems::FollowerCase& c) {
  problems::validate(c);
  FollowerPrediction out;
  const auto n = static_cast<Eigen::Index>(c.size());
  out.y.resize(n);
  out.v = Eigen::VectorXd::Constant(n, c.vy[0]);
  for (Eigen::Index i = 0; i < n; ++i)
    out.y(i) = c.y[0] + c.vy[0] * (c.t[static_cast<std::size_t>(i)] - c.t[0]);
  out.errors = trajectory_errors(c, out.y);
  return out;
}

FollowerPrediction idm_prediction(const problems::FollowerCase& c, const problems::IdmParameters& p,
                                  const problems::IdmSimulationOptions& simulation) {
  problems::validate(c);
  const problems::IdmTrajectory<double> sim =
      problems::simulate_idm_follower<double>(c, p.vector(), simulation);
  FollowerPrediction out{sim.y, sim.v, {}};
  out.errors = trajectory_errors(c, out.y);
  return out;
}

IdmEstimate calibrate_idm(const std::vector<problems::FollowerCase>& cases, const IdmFitOptions& o) {
  constexpr int np = problems::kIdmParameters;
  if (o.starts < 1)
    throw std::invalid_argument("IDM calibration: starts = " + std::to_string(o.starts) +
                                " must be >= 1");
  solvers::check_least_squares_solver(o.solver);
  problems::IdmProblemOptions po;
  po.free = o.free;
  po.start = o.start;
  po.bounds = o.bounds;
  po.objective = o.objective;
  po.simulation = o.simulation;
  problems::IdmProblem ip = problems::idm_problem(cases, po);
  solvers::LeastSquaresOptions so = o.solver_options;
  so.solver = o.solver;
  so.nlp.seed = o.seed;

  IdmEstimate e;
  e.free = ip.free;
  const Eigen::VectorXd lo = o.bounds.lower.vector(), hi = o.bounds.upper.vector();
  std::uint64_t rng = o.seed;
  bool have_best = false;
  for (int s = 0; s < o.starts; ++s) {
    Eigen::VectorXd p = o.start.vector();
    if (s > 0)
      for (int j : ip.free) p(j) = lo(j) + (hi(j) - lo(j)) * uniform01(rng);
    ip.problem.set_initial(problems::IdmProblem::kBlock, p);
    solvers::LeastSquaresResult r = solvers::solve_least_squares(ip.problem, so);
    ++e.starts_run;
    e.total_evaluations += r.residual_evaluations;
    if (r.success()) ++e.starts_succeeded;
    // The best successful solve wins; without any success, the first result is reported.
    const bool better = r.success() && std::isfinite(r.cost) &&
                        (!have_best || !e.solve.success() || r.cost < e.solve.cost);
    if (s == 0 || better) {
      e.solve = std::move(r);
      have_best = have_best || better;
    }
  }
  ip.problem.set_initial(problems::IdmProblem::kBlock, o.start.vector());

  e.values = e.solve.x.size() == np ? e.solve.x : o.start.vector();
  e.parameters = problems::IdmParameters::from_vector(e.values);

  std::vector<Eigen::VectorXd> predictions;
  for (const problems::FollowerCase& c : cases) {
    const FollowerPrediction pr = idm_prediction(c, e.parameters, o.simulation);
    e.per_case.push_back(pr.errors);
    predictions.push_back(pr.y);
  }
  e.errors = pooled_errors(cases, predictions);
  e.residuals = ip.problem.num_residuals();
  e.cost = ip.problem.cost(e.values);
  e.stderrs = Eigen::VectorXd::Zero(np);
  e.correlation = Eigen::MatrixXd::Identity(np, np);
  if (!e.solve.success()) return e;

  e.uncertainty = solvers::gauss_newton_uncertainty(ip.problem, e.values, std::vector<bool>(np, true), o.uncertainty);
  e.stderrs = e.uncertainty.stderrs;
  e.correlation = e.uncertainty.correlation;
  e.identifiable = true;
  for (int j : ip.free) {
    e.at_bound[static_cast<std::size_t>(j)] = e.uncertainty.flags[static_cast<std::size_t>(j)] == solvers::ParameterFlag::at_bound;
    e.identifiable = e.identifiable && e.uncertainty.identifiable(j);
  }
  return e;
}

}  // namespace mast::fitting
