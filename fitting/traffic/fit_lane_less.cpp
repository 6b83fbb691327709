#include "mast/fitting/traffic/fit_lane_less.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "mast/common/text.hpp"

namespace mast::fitting {
namespace {

using problems::IdentificationCase;

struct Interpolated {
  double x, y, vx, vy;
};

// Linear interpolation of a vehicle at time t inside its span; velocities from the data's
// columns when present, else the slope of the segment.
Interpolated interpolate(const VehicleTrajectory& v, double t) {
  const auto& T = v.t;
  std::size_t k = static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
  k = std::clamp<std::size_t>(k, 1, T.size() - 1);
  const double h = T[k] - T[k - 1], s = std::clamp((t - T[k - 1]) / h, 0.0, 1.0);
  auto lerp = [&](const std::vector<double>& a) { return a[k - 1] + s * (a[k] - a[k - 1]); };
  Interpolated out{lerp(v.x), lerp(v.y), 0, 0};
  if (v.vx.size() == T.size() && v.vy.size() == T.size()) {
    out.vx = lerp(v.vx), out.vy = lerp(v.vy);
  } else {
    out.vx = (v.x[k] - v.x[k - 1]) / h, out.vy = (v.y[k] - v.y[k - 1]) / h;
  }
  return out;
}

bool contains(const std::vector<int>& ids, int id) {
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

AxisErrors axis_errors(const Eigen::MatrixXd& e) {  // (K + 1) x n, row 0 unused
  AxisErrors a;
  const Eigen::Index K = e.rows() - 1, n = e.cols();
  a.vehicle_avg_abs.assign(static_cast<std::size_t>(n), 0.0);
  a.vehicle_max_abs.assign(static_cast<std::size_t>(n), 0.0);
  double sum2 = 0;
  for (Eigen::Index k = 1; k <= K; ++k) {
    const double s2 = e.row(k).squaredNorm();
    sum2 += s2;
    a.rms_t.push_back(std::sqrt(s2 / static_cast<double>(n)));
    a.rms_thesis_t.push_back(std::sqrt(s2) / static_cast<double>(n));
    a.rmsc += a.rms_t.back();
    a.avg_abs += e.row(k).cwiseAbs().sum() / static_cast<double>(n);
    for (Eigen::Index r = 0; r < n; ++r) {
      const double ae = std::abs(e(k, r));
      a.vehicle_avg_abs[static_cast<std::size_t>(r)] += ae / static_cast<double>(K);
      a.vehicle_max_abs[static_cast<std::size_t>(r)] = std::max(a.vehicle_max_abs[static_cast<std::size_t>(r)], ae);
      a.max_abs = std::max(a.max_abs, ae);
    }
  }
  if (K > 0) {
    a.rmsc /= static_cast<double>(K);
    a.avg_abs /= static_cast<double>(K);
    a.rms = std::sqrt(sum2 / static_cast<double>(K * n));
  }
  return a;
}

}  // namespace

WindowCase make_window_case(const TrajectorySet& set, const CaseOptions& o, const std::string& name) {
  auto fail = [&](const std::string& what) {
    std::ostringstream msg;
    msg << set.source << ": window '" << name << "' [" << o.t0 << ", " << o.t0 + o.duration << "] s: " << what;
    throw std::invalid_argument(msg.str());
  };
  if (!(o.step > 0) || !(o.duration >= o.step)) fail("step must be > 0 and duration >= step");
  const long K = std::lround(o.duration / o.step);
  const double t_end = o.t0 + static_cast<double>(K) * o.step;
  const double width = o.road_width > 0 ? o.road_width : set.road_width;
  if (!(width > 0)) fail("the road width is unknown (set road_width_m)");
  // The pseudo-leader is put beyond every cone: that needs a finite range ahead.
  if (!std::isfinite(o.cones.range_y)) fail("the cone range ahead (range_y_m) must be finite");

  WindowCase out;
  IdentificationCase& c = out.c;
  c.name = name;
  c.step = o.step;
  c.min_distance = o.min_distance;
  c.sigma_x = o.sigma_x, c.sigma_y = o.sigma_y;
  c.scene.road.width = width;
  c.scene.class_names = set.class_names;
  std::vector<const VehicleTrajectory*> used;
  for (const VehicleTrajectory& v : set.vehicles) {
    if (!o.only.empty() && !contains(o.only, v.id)) continue;
    const bool overlaps = v.t.back() >= o.t0 && v.t.front() <= t_end;
    if (v.t.front() <= o.t0 + 1e-9 && v.t.back() >= t_end - 1e-9) {
      used.push_back(&v);
    } else if (overlaps) {
      out.dropped.push_back(v.id);
    }
  }
  for (int id : o.replayed)
    if (std::none_of(used.begin(), used.end(), [&](const VehicleTrajectory* v) { return v->id == id; }))
      fail("replayed vehicle " + std::to_string(id) + " is not observed over the whole window");
  for (int id : o.modelled)
    if (std::none_of(used.begin(), used.end(), [&](const VehicleTrajectory* v) { return v->id == id; }))
      fail("modelled vehicle " + std::to_string(id) + " is not observed over the whole window");
  for (int id : o.only)
    if (std::none_of(used.begin(), used.end(), [&](const VehicleTrajectory* v) { return v->id == id; }))
      fail("vehicle " + std::to_string(id) + " is not observed over the whole window");
  for (const VehicleTrajectory* v : used) {
    const Interpolated s = interpolate(*v, o.t0);
    traffic::Vehicle veh;
    veh.x = s.x, veh.y = s.y, veh.vx = s.vx, veh.vy = s.vy;
    veh.length = v->length, veh.width = v->width, veh.vehicle_class = v->vehicle_class;
    veh.modelled = !contains(o.replayed, v->id) && (o.modelled.empty() || contains(o.modelled, v->id));
    c.scene.vehicles.push_back(veh);
    out.data_id.push_back(v->id);
  }
  c.modelled = traffic::modelled_ids(c.scene);
  if (c.modelled.empty()) fail("no vehicle to model (observed throughout the window and not replayed)");
  try {
    traffic::validate_scene(c.scene);
  } catch (const std::invalid_argument& e) {
    fail(std::string("at the window's start: ") + e.what() + " (case ids follow the data ids " +
         common::join(out.data_id) + ")");
  }

  // Observed scenes on the grid; tracks for the replayed vehicles.
  const auto n = static_cast<std::size_t>(c.scene.size());
  std::vector<traffic::TrafficScene> scenes(static_cast<std::size_t>(K) + 1, c.scene);
  double foremost = -std::numeric_limits<double>::infinity();
  for (long k = 0; k <= K; ++k)
    for (std::size_t i = 0; i < n; ++i) {
      const Interpolated s = interpolate(*used[i], o.t0 + static_cast<double>(k) * o.step);
      auto& v = scenes[static_cast<std::size_t>(k)].vehicles[i];
      v.x = s.x, v.y = s.y, v.vx = s.vx, v.vy = s.vy;
      foremost = std::max(foremost, s.y);
    }
  for (std::size_t i = 0; i < n; ++i) {
    if (c.scene.vehicles[i].modelled) continue;
    traffic::UnmodelledTrack tr;
    tr.vehicle = static_cast<int>(i);
    for (long k = 0; k <= K; ++k) {
      tr.t.push_back(static_cast<double>(k) * o.step);
      tr.x.push_back(scenes[static_cast<std::size_t>(k)].vehicles[i].x);
      tr.y.push_back(scenes[static_cast<std::size_t>(k)].vehicles[i].y);
    }
    c.tracks.push_back(std::move(tr));
  }
  c.leader_y0 = foremost + o.cones.range_y + 1;
  scenes.pop_back();  // graphs for steps 0..K-1
  c.graphs = problems::observed_graphs(scenes, o.step, o.cones, traffic::FreeVehicles::preferred_speed,
                                       c.leader_y0, 0.0, o.min_distance);
  const auto m = static_cast<Eigen::Index>(c.modelled.size());
  c.observed_x.resize(K + 1, m);
  c.observed_y.resize(K + 1, m);
  for (long k = 0; k <= K; ++k)
    for (Eigen::Index r = 0; r < m; ++r) {
      const Interpolated s = interpolate(*used[static_cast<std::size_t>(c.modelled[static_cast<std::size_t>(r)])],
                                         o.t0 + static_cast<double>(k) * o.step);
      c.observed_x(k, r) = s.x, c.observed_y(k, r) = s.y;
    }
  problems::validate(c);
  return out;
}

PredictionErrors prediction_errors(const IdentificationCase& c, const Eigen::MatrixXd& x,
                                   const Eigen::MatrixXd& y) {
  const Eigen::Index K = c.steps(), m = static_cast<Eigen::Index>(c.modelled.size());
  if (x.rows() != K + 1 || y.rows() != K + 1 || x.cols() != m || y.cols() != m)
    throw std::invalid_argument("prediction of case '" + c.name + "' has the wrong shape");
  PredictionErrors p;
  p.x = axis_errors(x - c.observed_x);
  p.y = axis_errors(y - c.observed_y);
  // Spacing to the vehicle leader with the largest Y weight in the observed graph.
  std::vector<int> row_of(static_cast<std::size_t>(c.scene.size()), -1);
  for (Eigen::Index r = 0; r < m; ++r) row_of[static_cast<std::size_t>(c.modelled[static_cast<std::size_t>(r)])] = static_cast<int>(r);
  std::vector<const traffic::UnmodelledTrack*> track(static_cast<std::size_t>(c.scene.size()), nullptr);
  for (const auto& tr : c.tracks) track[static_cast<std::size_t>(tr.vehicle)] = &tr;
  double se = 0, so = 0;
  for (Eigen::Index k = 1; k <= K; ++k) {
    const auto& g = c.graphs[static_cast<std::size_t>(std::min<Eigen::Index>(k, K - 1))];
    for (Eigen::Index r = 0; r < m; ++r) {
      const auto& ny = g.y[static_cast<std::size_t>(c.modelled[static_cast<std::size_t>(r)])];
      const traffic::Influence* lead = nullptr;
      for (const auto& e : ny)
        if (e.from >= 0 && (lead == nullptr || e.weight > lead->weight)) lead = &e;
      if (lead == nullptr) continue;
      double obs_lead = 0, sim_lead = 0;
      const int lr = row_of[static_cast<std::size_t>(lead->from)];
      if (lr >= 0) {
        obs_lead = c.observed_y(k, lr), sim_lead = y(k, lr);
      } else if (track[static_cast<std::size_t>(lead->from)] != nullptr) {
        traffic::Vehicle v;
        traffic::track_state(*track[static_cast<std::size_t>(lead->from)], static_cast<double>(k) * c.step, v);
        obs_lead = sim_lead = v.y;
      } else {
        const auto& v0 = c.scene.vehicles[static_cast<std::size_t>(lead->from)];
        obs_lead = sim_lead = v0.y + v0.vy * static_cast<double>(k) * c.step;
      }
      // Bumper to bumper, as the IDM's gap and Treiber's measure.
      const double half = 0.5 * (c.scene.vehicles[static_cast<std::size_t>(c.modelled[static_cast<std::size_t>(r)])].length +
                                 c.scene.vehicles[static_cast<std::size_t>(lead->from)].length);
      const double s_obs = obs_lead - c.observed_y(k, r) - half, s_sim = sim_lead - y(k, r) - half;
      se += (s_sim - s_obs) * (s_sim - s_obs);
      so += s_obs * s_obs;
      ++p.gap_samples;
    }
  }
  if (p.gap_samples > 0) {
    p.gap_rms = std::sqrt(se / p.gap_samples);
    p.gap_relative = std::sqrt(se / so);
  }
  return p;
}

PredictionErrors constant_velocity_errors(const IdentificationCase& c) {
  const Eigen::Index K = c.steps(), m = static_cast<Eigen::Index>(c.modelled.size());
  Eigen::MatrixXd x(K + 1, m), y(K + 1, m);
  const Eigen::VectorXd s = problems::observed_initial_state(c);
  for (Eigen::Index k = 0; k <= K; ++k)
    for (Eigen::Index r = 0; r < m; ++r) {
      const double t = static_cast<double>(k) * c.step;
      x(k, r) = s(4 * r) + s(4 * r + 2) * t;
      y(k, r) = s(4 * r + 1) + s(4 * r + 3) * t;
    }
  return prediction_errors(c, x, y);
}

Eigen::VectorXd initial_state_of(const std::vector<IdentificationCase>& cases,
                                 const problems::IdentificationSetup& s, const Eigen::VectorXd& theta,
                                 std::size_t case_index) {
  if (!s.fit_initial_state) return problems::observed_initial_state(cases.at(case_index));
  Eigen::Index j = static_cast<Eigen::Index>(s.free.size());
  for (std::size_t i = 0; i < case_index; ++i) j += 4 * static_cast<Eigen::Index>(cases[i].modelled.size());
  return theta.segment(j, 4 * static_cast<Eigen::Index>(cases.at(case_index).modelled.size()));
}

CasePrediction predict_case(const IdentificationCase& c, const problems::TrafficParameterValues& v,
                            const Eigen::VectorXd* initial_state) {
  const Eigen::VectorXd x0 = initial_state != nullptr ? *initial_state : problems::observed_initial_state(c);
  const auto sim = problems::simulate_identification_case<double>(c, v.gains, v.weight_exponent, x0);
  return {sim.x, sim.y};
}

LaneLessEstimate fit_lane_less(const std::vector<IdentificationCase>& cases,
                               const problems::IdentificationSetup& setup,
                               const LaneLessFitOptions& options) {
  if (options.starts < 1) throw std::invalid_argument("fit: starts must be >= 1");
  solvers::check_least_squares_solver(options.solver);
  const Eigen::VectorXd theta0 = problems::theta_start(cases, setup);
  const int n = static_cast<int>(theta0.size());
  const int nf = static_cast<int>(setup.free.size());
  LaneLessEstimate e;
  e.free = setup.free;
  std::mt19937_64 rng(options.seed);
  solvers::LeastSquaresOptions so = options.solver_options;
  so.solver = options.solver;
  so.nlp.seed = options.seed;
  problems::LaneLessIdentificationProblem best_problem;
  for (int s = 0; s < options.starts; ++s) {
    if (options.on_start) options.on_start(s, options.starts);
    Eigen::VectorXd start = theta0;
    if (s > 0)
      for (int q = 0; q < nf; ++q) {
        const auto i = static_cast<std::size_t>(setup.free[static_cast<std::size_t>(q)]);
        std::uniform_real_distribution<double> u(setup.lower[i], setup.upper[i]);
        start(q) = u(rng);
      }
    problems::LaneLessIdentificationProblem p = problems::lane_less_identification_problem(cases, setup, start);
    solvers::LeastSquaresResult r = solvers::solve_least_squares(p.problem, so);
    ++e.starts_run;
    e.evaluations += r.residual_evaluations;
    // The best successful start wins; without any success, the lowest cost.
    const bool better = r.x.size() == n && std::isfinite(r.cost) &&
                        (e.solve.x.size() == 0 || (r.success() && !e.solve.success()) ||
                         (r.success() == e.solve.success() && r.cost < e.solve.cost));
    if (better || e.solve.x.size() == 0) {
      e.solve = std::move(r);
      best_problem = std::move(p);
    }
  }
  e.theta = e.solve.x.size() == n ? e.solve.x : theta0;
  Eigen::VectorXd all = setup.fixed.as_vector();
  for (int q = 0; q < nf; ++q) all(static_cast<int>(setup.free[static_cast<std::size_t>(q)])) = e.theta(q);
  e.values = problems::TrafficParameterValues::from_vector(all);
  e.values.gains.vx_smoothing = setup.fixed.gains.vx_smoothing;
  e.estimate = e.theta.head(nf);
  e.stderrs = Eigen::VectorXd::Constant(nf, std::numeric_limits<double>::quiet_NaN());
  e.correlation = Eigen::MatrixXd::Constant(nf, nf, std::numeric_limits<double>::quiet_NaN());
  e.flags.assign(static_cast<std::size_t>(nf), solvers::ParameterFlag::none);
  if (!e.solve.success()) {
    e.message = "the solve did not succeed: no standard errors";
    return e;
  }
  // Relative standard errors mean something for the gains, not for positions and speeds.
  std::vector<bool> relative(static_cast<std::size_t>(n), false);
  for (int q = 0; q < nf; ++q) relative[static_cast<std::size_t>(q)] = true;
  e.uncertainty = solvers::gauss_newton_uncertainty(best_problem.problem, e.theta, relative, options.uncertainty);
  e.residual_scale = e.uncertainty.residual_scale;
  e.message = e.uncertainty.message;
  e.stderrs = e.uncertainty.stderrs.head(nf);
  e.correlation = e.uncertainty.correlation.topLeftCorner(nf, nf);
  for (int q = 0; q < nf; ++q) e.flags[static_cast<std::size_t>(q)] = e.uncertainty.flags[static_cast<std::size_t>(q)];
  return e;
}

solvers::ProfileInterval lane_less_profile(const std::vector<IdentificationCase>& cases,
                                           const problems::IdentificationSetup& setup,
                                           const LaneLessEstimate& e, int q, const LaneLessFitOptions& options,
                                           const solvers::ProfileOptions& profile) {
  if (q < 0 || q >= static_cast<int>(setup.free.size()))
    throw std::invalid_argument("profile: parameter index " + std::to_string(q) + " outside the " +
                                std::to_string(setup.free.size()) + " free parameters");
  if (!e.success()) throw std::invalid_argument("profile: the estimate did not succeed");
  // The problem of the first start: the scaling the estimate was found with.
  const problems::LaneLessIdentificationProblem p =
      problems::lane_less_identification_problem(cases, setup, problems::theta_start(cases, setup));
  solvers::LeastSquaresOptions so = options.solver_options;
  so.solver = options.solver;
  return solvers::profile_interval(p.problem, e.solve, q, so, profile);
}

}  // namespace mast::fitting
