#include "mast/problems/traffic/lane_less_identification.hpp"

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "mast/dynamics/integrators/rk4.hpp"
#include "mast/solvers/least_squares/residual_blocks.hpp"
#include "mast/solvers/nlp/autodiff.hpp"
#include "mast/common/text.hpp"
#include "mast/common/assert.hpp"

namespace mast::problems {
namespace {

using traffic::EdgeList;
using traffic::Influence;
using traffic::InfluenceGraphs;
using traffic::Vehicle;

[[noreturn]] void bad_case(const IdentificationCase& c, const std::string& what) {
  throw std::invalid_argument("identification case '" + c.name + "': " + what);
}

// A constant carrying `like`'s derivative size: AutoDiffScalar cannot mix an empty derivative
// with a sized one inside an expression (see solvers/nlp/autodiff.hpp).
template <class Scalar>
Scalar constant_like(double value, const Scalar& like) {
  if constexpr (std::is_same_v<Scalar, double>) {
    (void)like;
    return value;
  } else {
    return like * 0.0 + value;
  }
}

// The weights of one step's edges, per vehicle id and list, as Scalars of the parameters.
template <class Scalar>
struct StepWeights {
  std::vector<std::vector<Scalar>> y, left, right;
  const Scalar& operator()(EdgeList list, int i, std::size_t q, const Influence&) const {
    const auto& w = list == EdgeList::y ? y : (list == EdgeList::left ? left : right);
    return w[static_cast<std::size_t>(i)][q];
  }
};

}  // namespace

TrafficParameter traffic_parameter(const std::string& name) {
  for (int i = 0; i < kTrafficParameters; ++i)
    if (name == kTrafficParameterNames[static_cast<std::size_t>(i)]) return static_cast<TrafficParameter>(i);
  const std::vector<std::string> known(kTrafficParameterNames.begin(), kTrafficParameterNames.end());
  throw std::invalid_argument("unknown traffic parameter '" + name + "' (known: " + common::join(known) + ")");
}

Eigen::VectorXd TrafficParameterValues::as_vector() const {
  Eigen::VectorXd v(kTrafficParameters);
  v << gains.k_x, gains.b_x, gains.k_y, gains.b_y, gains.g_y, gains.k_tilde, gains.m,
      weight_exponent, gains.v_y0;
  return v;
}

TrafficParameterValues TrafficParameterValues::from_vector(const Eigen::VectorXd& v) {
  TrafficParameterValues p;
  p.gains.k_x = v(0), p.gains.b_x = v(1), p.gains.k_y = v(2), p.gains.b_y = v(3);
  p.gains.g_y = v(4), p.gains.k_tilde = v(5), p.gains.m = v(6), p.weight_exponent = v(7);
  p.gains.v_y0 = v(8);
  return p;
}

void validate(const IdentificationCase& c) {
  traffic::validate_scene(c.scene);
  const auto k = static_cast<Eigen::Index>(c.modelled.size());
  if (k == 0) bad_case(c, "no modelled vehicle");
  if (c.modelled != traffic::modelled_ids(c.scene)) bad_case(c, "modelled ids differ from the scene's");
  if (!(c.step > 0 && std::isfinite(c.step))) bad_case(c, "step = " + std::to_string(c.step) + " s must be > 0");
  if (c.substeps < 1) bad_case(c, "substeps must be >= 1");
  if (!(c.sigma_x > 0 && c.sigma_y > 0)) bad_case(c, "sigma_x and sigma_y must be > 0");
  if (c.steps() < 1) bad_case(c, "needs at least one step (two samples)");
  if (c.observed_x.rows() != c.steps() + 1 || c.observed_y.rows() != c.steps() + 1 ||
      c.observed_x.cols() != k || c.observed_y.cols() != k)
    bad_case(c, "observations must be (steps + 1) x modelled = " + std::to_string(c.steps() + 1) +
                    " x " + std::to_string(k));
  if (!c.observed_x.allFinite() || !c.observed_y.allFinite()) bad_case(c, "an observation is not finite");
  for (int s = 0; s < c.steps(); ++s)
    if (c.graphs[static_cast<std::size_t>(s)].size() != c.scene.size())
      bad_case(c, "graph of step " + std::to_string(s) + " has " +
                      std::to_string(c.graphs[static_cast<std::size_t>(s)].size()) + " vehicles, the scene " +
                      std::to_string(c.scene.size()));
}

Eigen::VectorXd observed_initial_state(const IdentificationCase& c) {
  Eigen::VectorXd s(4 * static_cast<Eigen::Index>(c.modelled.size()));
  for (std::size_t r = 0; r < c.modelled.size(); ++r) {
    const Vehicle& v = c.scene.vehicles[static_cast<std::size_t>(c.modelled[r])];
    s.segment<4>(4 * static_cast<Eigen::Index>(r)) << v.x, v.y, v.vx, v.vy;
  }
  return s;
}

template <class Scalar>
SimulatedPositions<Scalar> simulate_identification_case(
    const IdentificationCase& c, const traffic::LaneLessGains<Scalar>& p, const Scalar& exponent,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& state0) {
  using std::exp;
  using std::log;
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const auto k = static_cast<Eigen::Index>(c.modelled.size());
  std::vector<int> row_of(static_cast<std::size_t>(c.scene.size()), -1);
  for (Eigen::Index r = 0; r < k; ++r) row_of[static_cast<std::size_t>(c.modelled[static_cast<std::size_t>(r)])] = static_cast<int>(r);
  std::vector<const traffic::UnmodelledTrack*> track(static_cast<std::size_t>(c.scene.size()), nullptr);
  for (const auto& tr : c.tracks) track.at(static_cast<std::size_t>(tr.vehicle)) = &tr;
  std::vector<Vehicle> others = c.scene.vehicles;
  auto move_others = [&](double t) {
    for (std::size_t id = 0; id < others.size(); ++id) {
      if (others[id].modelled) continue;
      if (track[id] != nullptr) {
        traffic::track_state(*track[id], t, others[id]);
      } else {
        others[id].x = c.scene.vehicles[id].x + c.scene.vehicles[id].vx * t;
        others[id].y = c.scene.vehicles[id].y + c.scene.vehicles[id].vy * t;
      }
    }
  };
  auto leader_at = [&](double t) -> Scalar { return p.v_y0 * t + c.leader_y0; };

  SimulatedPositions<Scalar> out;
  out.x.resize(c.steps() + 1, k);
  out.y.resize(c.steps() + 1, k);
  Vec s = state0;
  for (Eigen::Index r = 0; r < k; ++r) out.x(0, r) = s(4 * r), out.y(0, r) = s(4 * r + 1);

  StepWeights<Scalar> w;
  const std::size_t n = static_cast<std::size_t>(c.scene.size());
  w.y.resize(n), w.left.resize(n), w.right.resize(n);
  traffic::LaneLessFrame frame;
  frame.modelled = &c.modelled;
  frame.row_of = &row_of;
  frame.others = &others;
  frame.road_width = c.scene.road.width;
  dynamics::Rk4Stages<Vec> stages(4 * k);
  const double h = c.step / c.substeps;
  for (int step = 0; step < c.steps(); ++step) {
    const double t0 = step * c.step;
    const InfluenceGraphs& g = c.graphs[static_cast<std::size_t>(step)];
    frame.graphs = &g;
    // Weights from the positions at the start of the step, held over it (as the simulation).
    move_others(t0);
    const Scalar leader = leader_at(t0);
    for (Eigen::Index r = 0; r < k; ++r) {
      const int id = c.modelled[static_cast<std::size_t>(r)];
      const Scalar &ax = s(4 * r), &ay = s(4 * r + 1);
      auto weigh = [&](const std::vector<Influence>& edges, std::vector<Scalar>& into, double total) {
        into.resize(edges.size());
        if (edges.empty()) return;
        Scalar sum = constant_like(0.0, ax);
        for (std::size_t q = 0; q < edges.size(); ++q) {
          const int from = edges[q].from;
          Scalar d;
          if (from >= 0 && row_of[static_cast<std::size_t>(from)] >= 0) {
            const Eigen::Index o = row_of[static_cast<std::size_t>(from)];
            d = traffic::edge_distance(from, ax, ay, s(4 * o), s(4 * o + 1), leader,
                                       c.scene.road.width, c.min_distance);
          } else {
            const Vehicle& b = from >= 0 ? others[static_cast<std::size_t>(from)] : others[static_cast<std::size_t>(id)];
            d = traffic::edge_distance(from, ax, ay, b.x, b.y, leader, c.scene.road.width, c.min_distance);
          }
          into[q] = exp(-exponent * log(d));
          sum += into[q];
        }
        for (Scalar& v : into) v = v * (total / sum);
      };
      weigh(g.y[static_cast<std::size_t>(id)], w.y[static_cast<std::size_t>(id)], 1.0);
      weigh(g.left[static_cast<std::size_t>(id)], w.left[static_cast<std::size_t>(id)], 0.5);
      weigh(g.right[static_cast<std::size_t>(id)], w.right[static_cast<std::size_t>(id)], 0.5);
    }
    auto f = [&](double t, const Vec& x, Vec& dx) {
      move_others(t);
      traffic::lane_less_rhs_into(frame, p, leader_at(t), x, dx, std::cref(w));
    };
    for (int q = 0; q < c.substeps; ++q) dynamics::rk4_step_into(f, t0 + q * h, s, h, stages);
    for (Eigen::Index r = 0; r < k; ++r) out.x(step + 1, r) = s(4 * r), out.y(step + 1, r) = s(4 * r + 1);
  }
  return out;
}

template SimulatedPositions<double> simulate_identification_case<double>(
    const IdentificationCase&, const traffic::LaneLessGains<double>&, const double&,
    const Eigen::VectorXd&);
template SimulatedPositions<solvers::AutoDiff> simulate_identification_case<solvers::AutoDiff>(
    const IdentificationCase&, const traffic::LaneLessGains<solvers::AutoDiff>&, const solvers::AutoDiff&,
    const Eigen::Matrix<solvers::AutoDiff, Eigen::Dynamic, 1>&);
template SimulatedPositions<BoundedAutoDiff> simulate_identification_case<BoundedAutoDiff>(
    const IdentificationCase&, const traffic::LaneLessGains<BoundedAutoDiff>&, const BoundedAutoDiff&,
    const Eigen::Matrix<BoundedAutoDiff, Eigen::Dynamic, 1>&);
template SimulatedPositions<SmallAutoDiff> simulate_identification_case<SmallAutoDiff>(
    const IdentificationCase&, const traffic::LaneLessGains<SmallAutoDiff>&, const SmallAutoDiff&,
    const Eigen::Matrix<SmallAutoDiff, Eigen::Dynamic, 1>&);

int theta_size(const std::vector<IdentificationCase>& cases, const IdentificationSetup& s) {
  int n = static_cast<int>(s.free.size());
  if (s.fit_initial_state)
    for (const auto& c : cases) n += 4 * static_cast<int>(c.modelled.size());
  return n;
}

Eigen::VectorXd theta_start(const std::vector<IdentificationCase>& cases, const IdentificationSetup& s) {
  Eigen::VectorXd theta(theta_size(cases, s));
  const Eigen::VectorXd fixed = s.fixed.as_vector();
  Eigen::Index j = 0;
  for (TrafficParameter q : s.free) theta(j++) = fixed(static_cast<int>(q));
  if (s.fit_initial_state)
    for (const auto& c : cases) {
      const Eigen::VectorXd x0 = observed_initial_state(c);
      theta.segment(j, x0.size()) = x0;
      j += x0.size();
    }
  return theta;
}

template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> identification_residuals(
    const std::vector<IdentificationCase>& cases, const IdentificationSetup& s,
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& theta) {
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  if (theta.size() != theta_size(cases, s) || theta.size() == 0)
    throw std::invalid_argument("identification: theta has " + std::to_string(theta.size()) +
                                " entries, expected " + std::to_string(theta_size(cases, s)) + " (> 0)");
  const Eigen::VectorXd fixed = s.fixed.as_vector();
  Vec all(kTrafficParameters);
  for (int i = 0; i < kTrafficParameters; ++i) all(i) = constant_like(fixed(i), theta(0));
  Eigen::Index j = 0;
  for (TrafficParameter q : s.free) all(static_cast<int>(q)) = theta(j++);
  traffic::LaneLessGains<Scalar> g;
  g.k_x = all(0), g.b_x = all(1), g.k_y = all(2), g.b_y = all(3), g.g_y = all(4);
  g.k_tilde = all(5), g.m = all(6), g.v_y0 = all(8);
  g.vx_smoothing = s.fixed.gains.vx_smoothing;
  const Scalar exponent = all(7);

  Eigen::Index rows = 0;
  for (const auto& c : cases)
    rows += 2 * static_cast<Eigen::Index>(c.modelled.size()) * (c.steps() + (s.fit_initial_state ? 1 : 0));
  Vec r(rows);
  Eigen::Index at = 0;
  for (const auto& c : cases) {
    const auto k = static_cast<Eigen::Index>(c.modelled.size());
    Vec x0(4 * k);
    if (s.fit_initial_state) {
      x0 = theta.segment(j, 4 * k);
      j += 4 * k;
    } else {
      const Eigen::VectorXd obs = observed_initial_state(c);
      for (Eigen::Index i = 0; i < 4 * k; ++i) x0(i) = constant_like(obs(i), theta(0));
    }
    const SimulatedPositions<Scalar> sim = simulate_identification_case<Scalar>(c, g, exponent, x0);
    for (int step = s.fit_initial_state ? 0 : 1; step <= c.steps(); ++step)
      for (Eigen::Index v = 0; v < k; ++v) {
        r(at++) = (sim.x(step, v) - c.observed_x(step, v)) / c.sigma_x;
        r(at++) = (sim.y(step, v) - c.observed_y(step, v)) / c.sigma_y;
      }
  }
  return r;
}

template Eigen::VectorXd identification_residuals<double>(const std::vector<IdentificationCase>&,
                                                          const IdentificationSetup&,
                                                          const Eigen::VectorXd&);
template Eigen::Matrix<solvers::AutoDiff, Eigen::Dynamic, 1> identification_residuals<solvers::AutoDiff>(
    const std::vector<IdentificationCase>&, const IdentificationSetup&,
    const Eigen::Matrix<solvers::AutoDiff, Eigen::Dynamic, 1>&);
template Eigen::Matrix<BoundedAutoDiff, Eigen::Dynamic, 1> identification_residuals<BoundedAutoDiff>(
    const std::vector<IdentificationCase>&, const IdentificationSetup&,
    const Eigen::Matrix<BoundedAutoDiff, Eigen::Dynamic, 1>&);
template Eigen::Matrix<SmallAutoDiff, Eigen::Dynamic, 1> identification_residuals<SmallAutoDiff>(
    const std::vector<IdentificationCase>&, const IdentificationSetup&,
    const Eigen::Matrix<SmallAutoDiff, Eigen::Dynamic, 1>&);

namespace {

// Residuals and their Jacobian by forward mode with derivative vectors of type AD.
template <class AD>
Eigen::MatrixXd jacobian_with(const std::vector<IdentificationCase>& cases, const IdentificationSetup& s,
                              const Eigen::VectorXd& theta, Eigen::VectorXd* residuals) {
  const auto n = theta.size();
  Eigen::Matrix<AD, Eigen::Dynamic, 1> th(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    th(j).value() = theta(j);
    th(j).derivatives() = Eigen::VectorXd::Unit(n, j);
  }
  const auto r = identification_residuals<AD>(cases, s, th);
  Eigen::MatrixXd J(r.size(), n);
  if (residuals != nullptr) residuals->resize(r.size());
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    if (residuals != nullptr) (*residuals)(i) = r(i).value();
    // Every residual is built from sized scalars; another size is a bug that would silently
    // zero a row of the gradient and of J^T J.
    MAST_ASSERT(r(i).derivatives().size() == n,
                "identification: residual " + std::to_string(i) + " carries " +
                    std::to_string(r(i).derivatives().size()) + " derivatives, expected " + std::to_string(n));
    J.row(i) = r(i).derivatives().transpose();
  }
  return J;
}

}  // namespace

Eigen::MatrixXd identification_jacobian(const std::vector<IdentificationCase>& cases,
                                        const IdentificationSetup& s, const Eigen::VectorXd& theta,
                                        Eigen::VectorXd* residuals) {
  if (theta.size() <= kSmallDerivatives) return jacobian_with<SmallAutoDiff>(cases, s, theta, residuals);
  return theta.size() <= kBoundedDerivatives ? jacobian_with<BoundedAutoDiff>(cases, s, theta, residuals)
                                             : jacobian_with<solvers::AutoDiff>(cases, s, theta, residuals);
}

LaneLessIdentificationProblem lane_less_identification_problem(
    const std::vector<IdentificationCase>& cases, const IdentificationSetup& s) {
  for (const auto& c : cases) validate(c);
  return lane_less_identification_problem(cases, s, theta_start(cases, s));
}

LaneLessIdentificationProblem lane_less_identification_problem(
    const std::vector<IdentificationCase>& cases, const IdentificationSetup& s,
    const Eigen::VectorXd& theta0) {
  if (cases.empty()) throw std::invalid_argument("identification: no case");
  for (const auto& c : cases) validate(c);
  const int n = theta_size(cases, s);
  if (n == 0) throw std::invalid_argument("identification: nothing to estimate (no free parameter, initial states fixed)");
  if (theta0.size() != n) throw std::invalid_argument("identification: start has the wrong size");
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, -solvers::kInf), hi = Eigen::VectorXd::Constant(n, solvers::kInf);
  for (std::size_t q = 0; q < s.free.size(); ++q) {
    const auto i = static_cast<std::size_t>(s.free[q]);
    lo(static_cast<Eigen::Index>(q)) = s.lower[i];
    hi(static_cast<Eigen::Index>(q)) = s.upper[i];
  }
  const Eigen::VectorXd start = theta0.cwiseMax(lo).cwiseMin(hi);
  const Eigen::MatrixXd J = identification_jacobian(cases, s, start);
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
  const double largest = J.colwise().norm().maxCoeff();
  for (int j = 0; j < n; ++j) {
    const double norm = J.col(j).norm();
    if (norm > 1e-8 * largest && std::isfinite(norm)) scale(j) = 1 / norm;
  }
  std::vector<std::string> names;
  for (TrafficParameter q : s.free) names.emplace_back(kTrafficParameterNames[static_cast<std::size_t>(q)]);
  if (s.fit_initial_state)
    for (std::size_t k = 0; k < cases.size(); ++k)
      for (std::size_t r = 0; r < cases[k].modelled.size(); ++r)
        for (const char* state : {"x", "y", "vx", "vy"})
          names.push_back("case " + std::to_string(k) + " vehicle " + std::to_string(cases[k].modelled[r]) + " " +
                          state + "(0)");
  LaneLessIdentificationProblem out;
  out.problem.add_parameters({LaneLessIdentificationProblem::kBlock, start, lo, hi, scale, names});
  auto shared_cases = std::make_shared<const std::vector<IdentificationCase>>(cases);
  auto setup = std::make_shared<const IdentificationSetup>(s);
  // One forward-mode pass gives residuals and Jacobian (derivative vectors on the stack for up to
  // kBoundedDerivatives unknowns: the simulation runs thousands of scalar operations, and
  // heap-allocated derivative vectors made it several times slower); residuals alone in double.
  out.problem.add_residuals(solvers::function_residuals(
      "position_errors", {LaneLessIdentificationProblem::kBlock}, static_cast<int>(J.rows()),
      [shared_cases, setup](solvers::Blocks x, Eigen::Ref<Eigen::VectorXd> r, std::vector<Eigen::MatrixXd>* jac) {
        const Eigen::VectorXd theta = x[0];
        if (jac == nullptr) {
          r = identification_residuals<double>(*shared_cases, *setup, theta);
          return;
        }
        Eigen::VectorXd res;
        (*jac)[0] = identification_jacobian(*shared_cases, *setup, theta, &res);
        r = res;
      }));
  return out;
}

std::vector<traffic::InfluenceGraphs> observed_graphs(
    const std::vector<traffic::TrafficScene>& scenes, double step, const traffic::ConeOptions& cones,
    traffic::FreeVehicles free_vehicles, double leader_y0, double v_y0, double min_distance) {
  std::vector<traffic::InfluenceGraphs> out(scenes.size());
  traffic::ConeGraphs cg;
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const double t = static_cast<double>(k) * step;
    traffic::InfluenceOptions io;
    io.leader_y = leader_y0 + v_y0 * t;
    io.free_vehicles = free_vehicles;
    io.min_distance = min_distance;
    try {
      traffic::cone_graphs(scenes[k], cones, traffic::ConeSearch::sorted_y, cg);
      traffic::influence_graphs(scenes[k], cg, cones, io, out[k]);
    } catch (const std::invalid_argument& e) {
      std::ostringstream msg;
      msg << "observed graphs at t = " << t << " s: " << e.what();
      throw std::invalid_argument(msg.str());
    }
  }
  return out;
}

}  // namespace mast::problems
