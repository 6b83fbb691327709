#include "mast/experiments/traffic_fit/vehicle_fit.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mast/experiments/results/json_number.hpp"
#include "mast/experiments/traffic_fit/follower_cases.hpp"
#include "mast/fitting/traffic/fit_lane_less.hpp"
#include "mast/fitting/traffic/idm_fit.hpp"
#include "mast/fitting/traffic/vehicle_split.hpp"

namespace mast::experiments::traffic_fit {
namespace {

using nlohmann::json;
using fitting::TrajectorySet;
using fitting::VehicleTrajectory;

// y of a vehicle at t inside its span, linear between samples.
double y_at(const VehicleTrajectory& v, double t) {
  const auto k = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(
      std::upper_bound(v.t.begin(), v.t.end(), t) - v.t.begin(), 1, static_cast<std::ptrdiff_t>(v.t.size()) - 1));
  const double s = std::clamp((t - v.t[k - 1]) / (v.t[k] - v.t[k - 1]), 0.0, 1.0);
  return v.y[k - 1] + s * (v.y[k] - v.y[k - 1]);
}

// The vehicles observed throughout [t0, t0 + duration] that come within `reach` of vehicle
// `me` along the road at a step of the window, `me` included: nothing farther is in a cone
// (range_y bounds the cones ahead; the X cone's reach along the road is below it on any road
// narrower than range_y), so the case needs no more.
std::vector<int> neighbourhood(const BatchConfig& c, const VehicleTrajectory& me, double t0, double duration,
                               double step, double reach) {
  const TrajectorySet& set = c.fit.data;
  const double t_end = t0 + duration;
  const long K = std::lround(duration / step);
  double lo = INFINITY, hi = -INFINITY;
  for (long k = 0; k <= K; ++k) {
    const double y = y_at(me, t0 + static_cast<double>(k) * step);
    lo = std::min(lo, y), hi = std::max(hi, y);
  }
  std::vector<int> out;
  for (std::size_t i = 0; i < set.vehicles.size(); ++i) {
    const VehicleTrajectory& v = set.vehicles[i];
    if (v.id == me.id) {
      out.push_back(v.id);
      continue;
    }
    if (!(v.t.front() <= t0 + 1e-9 && v.t.back() >= t_end - 1e-9)) continue;  // not in the case anyway
    const auto [vmin, vmax] = c.y_range[i];
    if (vmin > hi + reach || vmax < lo - reach) continue;  // never near, over its whole span
    for (long k = 0; k <= K; ++k) {
      const double t = t0 + static_cast<double>(k) * step;
      if (std::abs(y_at(v, t) - y_at(me, t)) <= reach) {
        out.push_back(v.id);
        break;
      }
    }
  }
  return out;
}

fitting::WindowCase window_case(const BatchConfig& c, const VehicleTrajectory& me, double t0, double duration,
                                const std::string& role) {
  fitting::CaseOptions o = c.fit.cases;
  o.t0 = t0;
  o.duration = duration;
  o.modelled = {me.id};
  double longest = 0;
  for (const auto& v : c.fit.data.vehicles) longest = std::max(longest, v.length);
  o.only = neighbourhood(c, me, t0, duration, o.step, o.cones.range_y + longest);
  return fitting::make_window_case(c.fit.data, o, "vehicle " + std::to_string(me.id) + " " + role);
}

struct Windows {
  fitting::WindowCase cal, val;
  bool has_val = false;
};

Windows windows_of(const BatchConfig& c, const fitting::VehicleWindow& w) {
  const VehicleTrajectory& me = c.fit.data.vehicle(w.id);
  Windows out;
  out.cal = window_case(c, me, w.t0, c.windows.calibration_s, "calibration");
  out.has_val = c.windows.validation_s > 0;
  if (out.has_val) out.val = window_case(c, me, w.validation_t0, c.windows.validation_s, "validation");
  return out;
}

double leader_fraction(const problems::FollowerCase& f) {
  const auto with = std::count_if(f.leader_y.begin(), f.leader_y.end(), [](double y) { return std::isfinite(y); });
  return f.leader_y.empty() ? 0.0 : static_cast<double>(with) / static_cast<double>(f.leader_y.size());
}

// Model and constant-velocity errors of one window, "<prefix>_model_x_rms_m", ...
void window_errors(json& into, const std::string& prefix, const fitting::WindowCase& wc,
                   const problems::TrafficParameterValues& values, const Eigen::VectorXd* x0, bool with_cv) {
  const auto p = fitting::predict_case(wc.c, values, x0);
  const auto e = fitting::prediction_errors(wc.c, p.x, p.y);
  into[prefix + "_model_x_rms_m"] = number_or_null(e.x.rms);
  into[prefix + "_model_y_rms_m"] = number_or_null(e.y.rms);
  into[prefix + "_model_gap_relative"] = number_or_null(e.gap_relative);
  if (!with_cv) return;
  const auto cv = fitting::constant_velocity_errors(wc.c);
  into[prefix + "_cv_x_rms_m"] = number_or_null(cv.x.rms);
  into[prefix + "_cv_y_rms_m"] = number_or_null(cv.y.rms);
  into[prefix + "_cv_gap_relative"] = number_or_null(cv.gap_relative);
}

void idm_errors(json& into, const std::string& prefix, const fitting::WindowCase& wc, const problems::IdmParameters& p) {
  const auto followers = follower_cases(wc.c, wc.data_id);
  const auto e = fitting::trajectory_errors(followers.front(), fitting::idm_prediction(followers.front(), p).y);
  into[prefix + "_idm_y_rms_m"] = number_or_null(e.rms_position);
  into[prefix + "_idm_gap_relative"] = number_or_null(e.relative_gap_error);
}

}  // namespace

json fit_vehicle(const BatchConfig& c, const fitting::VehicleWindow& w) {
  json r = {{"id", w.id},
            {"class", c.class_name(w.vehicle_class)},
            {"set", fitting::held_out(w.id, c.holdout_seed, c.holdout_fraction) ? "validation" : "fitting"},
            {"span_s", {w.span_start, w.span_end}},
            {"t0_s", w.t0},
            {"validation_t0_s", w.validation_t0}};
  if (!w.eligible()) {
    r["skipped"] = w.skip;
    return r;
  }
  Windows ws;
  try {
    ws = windows_of(c, w);
  } catch (const std::invalid_argument& e) {  // the data cannot make the window (off the road, ...)
    r["skipped"] = std::string("the window cannot be cut: ") + e.what();
    return r;
  }
  const auto followers = follower_cases(ws.cal.c, ws.cal.data_id);
  const double lead = leader_fraction(followers.front());
  r["leader_fraction"] = lead;
  r["neighbours"] = ws.cal.data_id.size() - 1;
  if (lead < c.min_leader_fraction) {
    std::ostringstream m;
    m << "no leader: a vehicle ahead in the observed graph at " << 100 * lead
      << " % of the calibration window's steps (min_leader_fraction " << c.min_leader_fraction << ")";
    r["skipped"] = m.str();
    return r;
  }

  const std::uint64_t seed = fitting::vehicle_seed(c.fit.seed, w.id);
  fitting::LaneLessFitOptions fo;
  fo.solver = c.fit.solver;
  fo.starts = c.fit.starts;
  fo.seed = seed;
  fitting::LaneLessEstimate e;
  try {
    e = fitting::fit_lane_less({ws.cal.c}, c.fit.setup, fo);
  } catch (const std::invalid_argument& ex) {
    r["skipped"] = std::string("the fit refused the window: ") + ex.what();
    return r;
  }
  r["status"] = std::string(solvers::to_string(e.solve.status));
  r["success"] = e.success();
  r["evaluations"] = e.evaluations;
  json est = json::object();
  for (std::size_t q = 0; q < e.free.size(); ++q)
    est[problems::kTrafficParameterNames[static_cast<std::size_t>(e.free[q])]] = {
        {"value", e.estimate(static_cast<Eigen::Index>(q))},
        {"stderr", number_or_null(e.stderrs(static_cast<Eigen::Index>(q)))},
        {"flag", solvers::to_string(e.flags[q])}};
  r["estimate"] = est;

  json errors = json::object();
  const Eigen::VectorXd x0 = fitting::initial_state_of({ws.cal.c}, c.fit.setup, e.theta, 0);
  window_errors(errors, "cal", ws.cal, e.values, &x0, true);
  if (ws.has_val) window_errors(errors, "val", ws.val, e.values, nullptr, true);

  if (c.fit.idm) {
    fitting::IdmFitOptions io;
    io.solver = c.fit.solver;
    io.seed = seed;
    fitting::IdmEstimate idm;
    try {
      idm = fitting::calibrate_idm(followers, io);
    } catch (const std::invalid_argument& ex) {  // recorded: the model's fit stands on its own
      r["idm"] = {{"status", std::string("refused: ") + ex.what()}, {"success", false}};
      r["errors"] = errors;
      return r;
    }
    r["idm"] = idm_record(idm);
    idm_errors(errors, "cal", ws.cal, idm.parameters);
    if (ws.has_val) idm_errors(errors, "val", ws.val, idm.parameters);
  }
  r["errors"] = errors;
  return r;
}

json predict_vehicle(const BatchConfig& c, const fitting::VehicleWindow& w, const problems::TrafficParameterValues& model,
                     const problems::IdmParameters& idm) {
  const Windows ws = windows_of(c, w);
  json out = json::object();
  window_errors(out, "cal", ws.cal, model, nullptr, false);
  if (ws.has_val) window_errors(out, "val", ws.val, model, nullptr, false);
  if (c.fit.idm) {
    idm_errors(out, "cal", ws.cal, idm);
    if (ws.has_val) idm_errors(out, "val", ws.val, idm);
  }
  return out;
}

}  // namespace mast::experiments::traffic_fit
