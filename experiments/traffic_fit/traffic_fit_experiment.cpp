// Identification of the lane-less model on real trajectories (thesis 8.4):
// calibration windows fit the chosen parameters (Ipopt on exact derivatives; a derivative-free
// NLopt method side by side), validation windows score the fitted model on data it has not
// seen, and both are compared with constant-velocity extrapolation and an IDM calibrated the
// same way on the same windows (longitudinal only). Data and config errors are found while
// parsing, before anything is written.
#include <cmath>
#include <iomanip>
#include <fstream>
#include <sstream>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/traffic_fit/follower_cases.hpp"
#include "mast/experiments/traffic_fit/idm_record.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_config.hpp"
#include "mast/experiments/traffic_fit/traffic_fit_kinds.hpp"
#include "mast/experiments/results/progress.hpp"
#include "mast/fitting/traffic/fit_lane_less.hpp"
#include "mast/fitting/traffic/idm_fit.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
namespace {

namespace tf = traffic_fit;
using problems::IdentificationCase;

nlohmann::json axis_json(const fitting::AxisErrors& a) {
  return {{"rmsc_m", a.rmsc}, {"avg_abs_m", a.avg_abs}, {"max_abs_m", a.max_abs}, {"rms_m", a.rms}};
}

nlohmann::json errors_json(const fitting::PredictionErrors& p) {
  return {{"x", axis_json(p.x)}, {"y", axis_json(p.y)}, {"gap_rms_m", number_or_null(p.gap_rms)},
          {"gap_relative", number_or_null(p.gap_relative)}, {"gap_samples", p.gap_samples}};
}

struct WindowResult {
  std::string name, role;  // role: calibration | validation
  fitting::PredictionErrors model, cv;
  fitting::TrajectoryErrors idm;
  bool idm_done = false;
  fitting::CasePrediction prediction;
  Eigen::MatrixXd idm_y;  // (K + 1) x modelled
};

class TrafficFitExperiment : public Experiment {
 public:
  explicit TrafficFitExperiment(tf::TrafficFitConfig c) : c_(std::move(c)) {}

  nlohmann::json inputs() const override { return c_.inputs(); }

  ExperimentResult run() const override {
    ExperimentResult result;
    const auto& calib = c_.calibration;
    std::vector<IdentificationCase> cases;
    for (const auto& w : calib) cases.push_back(w.c);
    fitting::LaneLessFitOptions fo;
    fo.solver = c_.solver;
    fo.starts = c_.starts;
    fo.seed = c_.seed;
    // A line per start on a terminal, for multi-start fits (one start is one solve: no line).
    Progress progress = Progress::on_stderr(static_cast<std::size_t>(c_.starts), "traffic fit starts");
    if (c_.starts > 1) fo.on_start = [&](int, int) { progress.step(c_.solver); };
    const fitting::LaneLessEstimate e = fitting::fit_lane_less(cases, c_.setup, fo);
    progress.finish();
    nlohmann::json est = nlohmann::json::object();
    for (std::size_t q = 0; q < e.free.size(); ++q) {
      const auto i = static_cast<std::size_t>(e.free[q]);
      const double v = e.estimate(static_cast<Eigen::Index>(q));
      const solvers::ParameterFlag flag = e.flags[q];
      est[problems::kTrafficParameterNames[i]] = {
          {"value", v},
          // On a bound the optimum is not stationary: the standard error means little there.
          {"at_bound", flag == solvers::ParameterFlag::at_bound},
          {"flag", solvers::to_string(flag)},
          {"stderr", number_or_null(e.stderrs(static_cast<Eigen::Index>(q)))},
          {"unit", problems::kTrafficParameterUnits[i]}};
    }
    nlohmann::json corr = nlohmann::json::array();
    for (Eigen::Index a = 0; a < e.correlation.rows(); ++a) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index b = 0; b < e.correlation.cols(); ++b) row.push_back(number_or_null(e.correlation(a, b)));
      corr.push_back(row);
    }
    auto& out = result.outputs;
    out["estimate"] = est;
    out["correlation"] = corr;
    out["status"] = std::string(solvers::to_string(e.solve.status));
    out["solver"] = c_.solver;
    out["evaluations"] = e.evaluations;
    out["starts"] = e.starts_run;
    out["residual_scale"] = e.residual_scale;
    if (!e.message.empty()) out["stderr_note"] = e.message;
    const Eigen::VectorXd all = e.values.as_vector();
    for (int i = 0; i < problems::kTrafficParameters; ++i)
      out["parameters"][problems::kTrafficParameterNames[static_cast<std::size_t>(i)]] = all(i);

    // The derivative-free method on the same problem, for the record (fit time and evaluations
    // are measured in the benchmark; here the optimum and the evaluation count).
    if (!c_.compare_solver.empty()) {
      fitting::LaneLessFitOptions dfo = fo;
      dfo.solver = c_.compare_solver;
      const auto d = fitting::fit_lane_less(cases, c_.setup, dfo);
      nlohmann::json dest = nlohmann::json::object();
      for (std::size_t q = 0; q < d.free.size(); ++q)
        dest[problems::kTrafficParameterNames[static_cast<std::size_t>(d.free[q])]] = d.estimate(static_cast<Eigen::Index>(q));
      out["compare_solver"] = {{"solver", c_.compare_solver}, {"status", std::string(solvers::to_string(d.solve.status))},
                               {"evaluations", d.evaluations}, {"estimate", dest},
                               {"cost", d.solve.cost}, {"cost_main", e.solve.cost}};
    }

    // IDM on the calibration windows' followers, calibrated the same way.
    fitting::IdmEstimate idm;
    bool idm_ok = false;
    if (c_.idm) {
      std::vector<problems::FollowerCase> followers;
      for (const auto& w : calib)
        for (auto& f : tf::follower_cases(w.c, w.data_id)) followers.push_back(std::move(f));
      fitting::IdmFitOptions io;
      io.solver = c_.solver;
      idm = fitting::calibrate_idm(followers, io);
      idm_ok = idm.success();
      out["idm"] = tf::idm_record(idm);
    }

    std::vector<WindowResult> windows;
    for (std::size_t w = 0; w < calib.size() + c_.validation.size(); ++w) {
      const bool is_cal = w < calib.size();
      const fitting::WindowCase& wc = is_cal ? calib[w] : c_.validation[w - calib.size()];
      WindowResult r;
      r.name = wc.c.name;
      r.role = is_cal ? "calibration" : "validation";
      Eigen::VectorXd x0 = problems::observed_initial_state(wc.c);
      if (is_cal) x0 = fitting::initial_state_of(cases, c_.setup, e.theta, w);
      r.prediction = fitting::predict_case(wc.c, e.values, &x0);
      r.model = fitting::prediction_errors(wc.c, r.prediction.x, r.prediction.y);
      r.cv = fitting::constant_velocity_errors(wc.c);
      if (c_.idm && idm_ok) {
        const auto followers = tf::follower_cases(wc.c, wc.data_id);
        std::vector<Eigen::VectorXd> ys;
        r.idm_y.resize(wc.c.steps() + 1, static_cast<Eigen::Index>(followers.size()));
        for (std::size_t f = 0; f < followers.size(); ++f) {
          ys.push_back(fitting::idm_prediction(followers[f], idm.parameters).y);
          r.idm_y.col(static_cast<Eigen::Index>(f)) = ys.back();
        }
        r.idm = fitting::pooled_errors(followers, ys);
        r.idm_done = true;
      }
      windows.push_back(std::move(r));
    }

    // Summary per role, tables per window.
    common::CsvTable series({"window", "role", "t_s", "vehicle", "x_obs_m", "y_obs_m", "x_model_m",
                             "y_model_m", "x_cv_m", "y_cv_m", "y_idm_m"},
                            {"role"});
    common::CsvTable rms({"window", "role", "t_s", "rms_x_model_m", "rms_y_model_m", "rms_x_cv_m",
                          "rms_y_cv_m", "rms_y_idm_m"},
                         {"role"});
    std::ostringstream md;
    md << "# Lane-less model identification: " << c_.source << "\n\n";
    // The estimates with their standard errors and uncertainty flags (solvers/least_squares/uncertainty.hpp).
    md << "Fit: " << c_.solver << ", " << solvers::to_string(e.solve.status) << ", " << e.evaluations
       << " residual evaluations.\n\n| parameter | estimate | standard error | unit | flag |\n|---|---|---|---|---|\n";
    const auto significant = [](double v) {  // 4 significant digits, as the report's other numbers
      std::ostringstream os;
      os << std::setprecision(4) << v;
      return os.str();
    };
    for (std::size_t q = 0; q < e.free.size(); ++q) {
      const auto i = static_cast<std::size_t>(e.free[q]);
      const double se = e.stderrs(static_cast<Eigen::Index>(q));
      md << "| " << problems::kTrafficParameterNames[i] << " | " << significant(e.estimate(static_cast<Eigen::Index>(q)))
         << " | " << (std::isfinite(se) ? significant(se) : std::string("n/a")) << " | "
         << problems::kTrafficParameterUnits[i] << " | " << solvers::to_string(e.flags[q]) << " |\n";
    }
    if (c_.idm && idm.uncertainty.flags.size() == static_cast<std::size_t>(problems::kIdmParameters)) {
      md << "\nIDM baseline: " << solvers::to_string(idm.solve.status);
      for (const std::string& f : idm.uncertainty.flag_descriptions(
               {"v0", "T", "s0", "a", "b"}))
        md << "; " << f;
      md << ".\n";
    }
    md << "\n";
    md << "| window | role | model X RMS (m) | model Y RMS (m) | CV X RMS (m) | CV Y RMS (m) | IDM Y RMS (m) "
          "| model gap rel. | CV gap rel. | IDM gap rel. |\n|---|---|---|---|---|---|---|---|---|---|\n";
    nlohmann::json per_window = nlohmann::json::array();
    for (std::size_t w = 0; w < windows.size(); ++w) {
      const auto& r = windows[w];
      const fitting::WindowCase& wc = w < calib.size() ? calib[w] : c_.validation[w - calib.size()];
      const auto& c = wc.c;
      const Eigen::VectorXd s = problems::observed_initial_state(c);
      for (int k = 0; k <= c.steps(); ++k) {
        const double t = k * c.step;
        for (std::size_t v = 0; v < c.modelled.size(); ++v) {
          const auto vi = static_cast<Eigen::Index>(v);
          series.add_cells({static_cast<double>(w), std::string(w < calib.size() ? "calibration" : "validation"), t,
                          static_cast<double>(wc.data_id[static_cast<std::size_t>(c.modelled[v])]),
                          c.observed_x(k, vi), c.observed_y(k, vi), r.prediction.x(k, vi), r.prediction.y(k, vi),
                          s(4 * vi) + s(4 * vi + 2) * t, s(4 * vi + 1) + s(4 * vi + 3) * t,
                          r.idm_done ? r.idm_y(k, vi) : std::nan("")});
        }
        if (k > 0)
          rms.add_cells({static_cast<double>(w), std::string(w < calib.size() ? "calibration" : "validation"), t,
                       r.model.x.rms_t[static_cast<std::size_t>(k - 1)], r.model.y.rms_t[static_cast<std::size_t>(k - 1)],
                       r.cv.x.rms_t[static_cast<std::size_t>(k - 1)], r.cv.y.rms_t[static_cast<std::size_t>(k - 1)],
                       r.idm_done ? (r.idm_y.row(k) - c.observed_y.row(k)).norm() / std::sqrt(static_cast<double>(c.modelled.size()))
                                  : std::nan("")});
      }
      auto fmt = [](double v) { return std::isfinite(v) ? common::fixed(v, 3) : std::string("-"); };
      md << "| " << r.name << " | " << r.role << " | " << fmt(r.model.x.rms) << " | " << fmt(r.model.y.rms) << " | "
         << fmt(r.cv.x.rms) << " | " << fmt(r.cv.y.rms) << " | " << (r.idm_done ? fmt(r.idm.rms_position) : "-")
         << " | " << fmt(r.model.gap_relative) << " | " << fmt(r.cv.gap_relative) << " | "
         << (r.idm_done ? fmt(r.idm.relative_gap_error) : "-") << " |\n";
      nlohmann::json j = {{"name", r.name}, {"role", r.role}, {"model", errors_json(r.model)}, {"constant_velocity", errors_json(r.cv)},
                          {"vehicles", wc.data_id.size()}, {"modelled", c.modelled.size()}, {"dropped", wc.dropped}};
      if (r.idm_done)
        j["idm"] = {{"y_rms_m", r.idm.rms_position}, {"gap_rms_m", number_or_null(r.idm.rms_gap)},
                    {"gap_relative", number_or_null(r.idm.relative_gap_error)}};
      per_window.push_back(j);
    }
    // Per-vehicle table of every window (Tables 8.2-8.3).
    md << "\n## Per vehicle (average and maximum absolute error, as Tables 8.2-8.3)\n\n"
          "| window | vehicle | avg X (m) | avg Y (m) | max X (m) | max Y (m) |\n|---|---|---|---|---|---|\n";
    for (std::size_t w = 0; w < windows.size(); ++w) {
      const auto& r = windows[w];
      const fitting::WindowCase& wc = w < calib.size() ? calib[w] : c_.validation[w - calib.size()];
      for (std::size_t v = 0; v < wc.c.modelled.size(); ++v) {
        char line[256];
        std::snprintf(line, sizeof line, "| %s | %d | %.4f | %.4f | %.4f | %.4f |\n", r.name.c_str(),
                      wc.data_id[static_cast<std::size_t>(wc.c.modelled[v])], r.model.x.vehicle_avg_abs[v],
                      r.model.y.vehicle_avg_abs[v], r.model.x.vehicle_max_abs[v], r.model.y.vehicle_max_abs[v]);
        md << line;
      }
    }
    // Where the model does not beat constant velocity, say so.
    std::vector<std::string> losses;
    for (const auto& r : windows) {
      // Ties (both exact, e.g. no lateral motion at all) are not losses.
      auto loses = [](double model, double cv) { return model > cv + 1e-9 * std::max(1.0, cv) || !std::isfinite(model); };
      if (loses(r.model.y.rms, r.cv.y.rms)) losses.push_back(r.name + " (Y)");
      if (loses(r.model.x.rms, r.cv.x.rms)) losses.push_back(r.name + " (X)");
    }
    md << "\n";
    if (losses.empty()) {
      md << "The lane-less model beats (or ties) constant-velocity extrapolation in every window and direction.\n";
    } else {
      md << "The lane-less model does NOT beat constant-velocity extrapolation in:";
      for (const auto& l : losses) md << " " << l;
      md << ".\n";
    }
    // Consolidated over the windows of each role as Table 8.1: (8.5) and (8.6) average the
    // windows' values, (8.7) takes the largest.
    md << "\n## Consolidated (Table 8.1: (8.5)-(8.6) averaged over the windows, (8.7) the largest)\n\n"
          "| role | e_RMSC X (m) | e_RMSC Y (m) | avg abs X (m) | avg abs Y (m) | max abs X (m) | max abs Y (m) |\n"
          "|---|---|---|---|---|---|---|\n";
    for (const char* role : {"calibration", "validation"}) {
      double rx = 0, ry = 0, ax = 0, ay = 0, mx = 0, my = 0;
      int count = 0;
      for (const auto& r : windows) {
        if (r.role != role) continue;
        ++count;
        rx += r.model.x.rmsc, ry += r.model.y.rmsc, ax += r.model.x.avg_abs, ay += r.model.y.avg_abs;
        mx = std::max(mx, r.model.x.max_abs), my = std::max(my, r.model.y.max_abs);
      }
      if (count == 0) continue;
      rx /= count, ry /= count, ax /= count, ay /= count;
      out["consolidated"][role] = {{"x", {{"rmsc_m", rx}, {"avg_abs_m", ax}, {"max_abs_m", mx}}},
                                   {"y", {{"rmsc_m", ry}, {"avg_abs_m", ay}, {"max_abs_m", my}}},
                                   {"windows", count}};
      char line[256];
      std::snprintf(line, sizeof line, "| %s | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f |\n", role, rx, ry, ax, ay, mx, my);
      md << line;
    }
    out["windows"] = per_window;
    out["model_loses_to_cv"] = losses;
    result.tables = {{"predictions.csv", series}, {"rms_over_time.csv", rms}};
    result.texts = {{"report.md", md.str()}};
    result.success = e.success();
    result.status = out["status"];
    return result;
  }

 private:
  tf::TrafficFitConfig c_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  return std::make_unique<TrafficFitExperiment>(tf::read_traffic_fit_config(root, {}));
}

}  // namespace

ExperimentKind traffic_fit_kind() {
  return {"traffic_fit",
          "Thesis 8.4 on real data: lane-less model parameters by Ipopt with exact derivatives, "
          "calibration and validation windows, constant-velocity and IDM baselines",
          parse, "traffic_fit.py"};
}

ExperimentResult run_traffic_fit(const std::filesystem::path& config, const std::string& data,
                                 const std::string& format, nlohmann::json* inputs,
                                 const std::string& solver) {
  const ConfigTable root = ConfigTable::load(config);
  const std::string kind = root.table("experiment").string("kind");
  if (kind != "traffic_fit")
    throw InputError(config.string() + ": experiment.kind = '" + kind + "', mast fit traffic needs 'traffic_fit'");
  auto c = tf::read_traffic_fit_config(root, data, format);
  if (!solver.empty()) {
    solvers::check_least_squares_solver(solver);
    c.solver = solver;
  }
  if (inputs != nullptr) *inputs = c.inputs();
  return TrafficFitExperiment(c).run();
}

}  // namespace mast::experiments
