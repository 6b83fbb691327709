// Lane-less traffic scenes (thesis 8.4: case S1, congested with a fixed graph; case S3, sparse
// with overtaking and lateral moves; Figs. 8.2-8.3 and 8.9) simulated with
// dynamics/traffic/lane_less_simulation.hpp. Writes the trajectories with each vehicle's
// layer, the influence edges at every graph interval (for the figures), the switching times,
// and, for a fixed graph, the limits of Theorems 8-10 against the simulation's end state; for a
// switching run, the dwell-time certificate (Theorem 12: Morse/Lyapunov/LMI bounds of
// problems/dwell_time) of the longitudinal modes Gamma~_sigma visited, beside the measured
// dwell times.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "mast/experiments/results/certificate_json.hpp"
#include "mast/experiments/consensus/mode_family_config.hpp"
#include "mast/experiments/traffic/overlap_json.hpp"
#include "mast/experiments/traffic/traffic_config.hpp"
#include "mast/experiments/traffic/traffic_kinds.hpp"
#include "mast/problems/dwell_time/dwell_time_certificate.hpp"
#include "mast/problems/dwell_time/mode_family.hpp"
#include "mast/common/text.hpp"
#include "mast/experiments/results/json_number.hpp"

namespace mast::experiments {
namespace {

namespace tr = dynamics::traffic;
using common::fixed;

struct Setup {
  traffic::TrafficConfig config;
  bool certify = false;
  problems::DwellTimeCertificateOptions certificate;
};

double neighbour_value(const tr::Influence& e, const std::vector<tr::Vehicle>& v, double leader_y,
                       double width, bool along) {
  if (e.from == tr::kPseudoLeader) return leader_y;
  if (e.from == tr::kLeftEdge) return 0;
  if (e.from == tr::kRightEdge) return width;
  return along ? v[static_cast<std::size_t>(e.from)].y : v[static_cast<std::size_t>(e.from)].x;
}

class LaneLessExperiment : public Experiment {
 public:
  explicit LaneLessExperiment(Setup s) : s_(std::move(s)) {}

  nlohmann::json inputs() const override {
    nlohmann::json in = s_.config.inputs();
    in["certificate"] = {{"enabled", s_.certify}, {"lyapunov", s_.certificate.lyapunov},
                         {"lmi", s_.certificate.lmi}, {"lower_bound", s_.certificate.lower_bound}};
    return in;
  }

  ExperimentResult run() const override {
    const auto& scene = s_.config.scene;
    const auto& o = s_.config.options;
    const tr::LaneLessTrace trace = tr::simulate_lane_less(scene, s_.config.tracks, o);
    const int n = scene.size();

    // Trajectories with the layer of the graph in force at each sample.
    common::CsvTable traj({"t_s", "vehicle", "x_m", "y_m", "vx_mps", "vy_mps", "modelled",
                            "layer_y", "graph", "leader_y_m"});
    std::size_t gi = 0;
    for (const auto& sample : trace.samples) {
      while (gi + 1 < trace.interval_start.size() && sample.t >= trace.interval_start[gi + 1] - 1e-9) ++gi;
      const tr::InfluenceGraphs& g = trace.graphs[gi];
      for (int i = 0; i < n; ++i) {
        const auto& v = sample.vehicles[static_cast<std::size_t>(i)];
        traj.add_row({sample.t, static_cast<double>(i), v.x, v.y, v.vx, v.vy, v.modelled ? 1.0 : 0.0,
                      static_cast<double>(g.layer_y[static_cast<std::size_t>(i)]), static_cast<double>(gi),
                      sample.leader_y});
      }
    }
    // Edges of every graph interval: kind 0 = Y, 1 = left, 2 = right; from -1/-2/-3 as in
    // influence_graphs.hpp.
    common::CsvTable edges({"graph", "start_s", "to", "from", "kind", "weight"});
    for (std::size_t k = 0; k < trace.graphs.size(); ++k) {
      const auto& g = trace.graphs[k];
      for (int i = 0; i < n; ++i) {
        int kind = 0;
        for (const auto* lists : {&g.y, &g.left, &g.right}) {
          for (const tr::Influence& e : (*lists)[static_cast<std::size_t>(i)])
            edges.add_row({static_cast<double>(k), trace.interval_start[k], static_cast<double>(i),
                           static_cast<double>(e.from), static_cast<double>(kind), e.weight});
          ++kind;
        }
      }
    }
    common::CsvTable switches({"t_s", "vehicles_changed"});
    nlohmann::json sw = nlohmann::json::array();
    for (const auto& r : trace.switches) {
      switches.add_row({r.t, static_cast<double>(r.changed.size())});
      sw.push_back({{"t_s", r.t}, {"changed", r.changed}});
    }
    std::vector<double> dwell;
    for (std::size_t k = 1; k < trace.interval_start.size(); ++k)
      dwell.push_back(trace.interval_start[k] - trace.interval_start[k - 1]);
    const double min_dwell = dwell.empty() ? NAN : *std::min_element(dwell.begin(), dwell.end());

    // Theorems 8-10 at the end of the run, for the graph in force there.
    const auto& end = trace.samples.back();
    const tr::InfluenceGraphs& g_end = trace.graphs.back();
    const double spacing = o.gains.g_y + o.gains.k_tilde * o.gains.v_y0;
    double speed_error = 0, lateral_speed = 0, layer_error = 0, average_error = 0;
    for (int id : trace.modelled) {
      const auto& v = end.vehicles[static_cast<std::size_t>(id)];
      speed_error = std::max(speed_error, std::abs(v.vy - o.gains.v_y0));
      lateral_speed = std::max(lateral_speed, std::abs(v.vx));
      layer_error = std::max(layer_error, std::abs(end.leader_y - v.y - g_end.layer_y[static_cast<std::size_t>(id)] * spacing));
      double avg = 0;
      for (const auto* side : {&g_end.left, &g_end.right})
        for (const tr::Influence& e : (*side)[static_cast<std::size_t>(id)])
          avg += e.weight * neighbour_value(e, end.vehicles, end.leader_y, scene.road.width, false);
      average_error = std::max(average_error, std::abs(v.x - avg));
    }

    // Theorem 12: certificate of the longitudinal modes visited (graphs with a path from a_0).
    nlohmann::json cert_json = nullptr;
    double certified = NAN;
    std::string cert_status = "not requested";
    if (s_.certify) {
      std::vector<Eigen::MatrixXd> modes;
      std::vector<std::string> names;
      for (std::size_t k = 0; k < trace.graphs.size(); ++k) {
        Eigen::MatrixXd A = tr::longitudinal_disagreement_matrix(trace.graphs[k], trace.modelled, o.gains);
        bool duplicate = false;
        for (const auto& M : modes) duplicate = duplicate || (M - A).cwiseAbs().maxCoeff() < 1e-12;
        if (duplicate) continue;
        const double rightmost = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues().real().maxCoeff();
        if (rightmost >= 0) continue;  // a free vehicle: no path from a_0^y
        modes.push_back(std::move(A));
        names.push_back("graph " + std::to_string(k) + " from t = " + fixed(trace.interval_start[k], 1) + " s");
      }
      if (!modes.empty()) {
        const auto family = problems::mode_family(modes, names);
        const auto cert = problems::certify_dwell_time(family, s_.certificate);
        cert_json = certificate_json(family, cert);
        certified = cert.dwell_time;
        cert_status = cert.status;
      } else {
        cert_status = "no mode with a path from the pseudo-leader";
      }
    }

    std::ostringstream md;
    md << "| graph | from (s) | dwell (s) | layers (Y) | Y edges | X edges |\n|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < trace.graphs.size(); ++k) {
      const auto& g = trace.graphs[k];
      std::size_t ey = 0, ex = 0;
      for (int id : trace.modelled) {
        ey += g.y[static_cast<std::size_t>(id)].size();
        ex += g.left[static_cast<std::size_t>(id)].size() + g.right[static_cast<std::size_t>(id)].size();
      }
      const double until = k + 1 < trace.interval_start.size() ? trace.interval_start[k + 1] : o.duration;
      md << "| " << k << " | " << fixed(trace.interval_start[k], 1) << " | " << fixed(until - trace.interval_start[k], 1)
         << " | " << g.layers_y() << " | " << ey << " | " << ex << " |\n";
    }
    md << "\nAt t = " << fixed(end.t, 1) << " s: max |v_y - v_y0| = " << fixed(speed_error, 4)
       << " m/s, max |v_x| = " << fixed(lateral_speed, 4) << " m/s, max |(y_0 - y_i) - layer_i (g_y + k~ v_y0)| = "
       << fixed(layer_error, 3) << " m, max |x_i - weighted average of neighbours| = " << fixed(average_error, 3)
       << " m (Theorems 8-10 predict 0 for a fixed graph as t grows).\n";
    const tr::OverlapRecord& ov = trace.overlaps;
    auto pair = [](int a, int b) { return "vehicles " + std::to_string(a) + " and " + std::to_string(b); };
    md << "Footprints over " << ov.instants << " instants (every graph update and the end): ";
    if (ov.events == 0) {
      md << "no overlap";
    } else {
      md << ov.events << " overlapping (pair, instant) events, the first at t = " << fixed(ov.first_t, 1)
         << " s (" << pair(ov.first_a, ov.first_b) << "), the deepest " << fixed(ov.max_depth, 3)
         << " m at t = " << fixed(ov.max_depth_t, 1) << " s (" << pair(ov.max_depth_a, ov.max_depth_b) << ")";
    }
    if (std::isfinite(ov.min_separation))
      md << "; smallest separation " << fixed(ov.min_separation, 3) << " m at t = " << fixed(ov.min_separation_t, 1)
         << " s (" << pair(ov.min_separation_a, ov.min_separation_b) << ")";
    md << ".\n";
    if (s_.certify)
      md << "Theorem 12: certified dwell time " << fixed(certified, 3) << " s (" << cert_status
         << "); shortest measured dwell " << fixed(min_dwell, 2) << " s.\n";

    ExperimentResult result;
    result.tables = {{"trajectories.csv", traj}, {"edges.csv", edges}, {"switches.csv", switches}};
    nlohmann::json sizes = nlohmann::json::array();
    for (const auto& v : scene.vehicles)
      sizes.push_back({{"length_m", v.length}, {"width_m", v.width}, {"modelled", v.modelled}});
    result.texts = {{"graphs.md", md.str()},
                    {"plot_parameters.json",
                     nlohmann::json{{"road_width_m", scene.road.width}, {"vehicles", sizes}}.dump(2) + "\n"}};
    result.outputs = {{"vehicles", n},
                      {"modelled", static_cast<int>(trace.modelled.size())},
                      {"graph_updates", trace.updates},
                      {"graph_switches", static_cast<int>(trace.switches.size())},
                      {"switches", sw},
                      {"dwell_times_s", dwell},
                      {"shortest_dwell_s", number_or_null(min_dwell)},
                      {"held_switches", trace.held_switches},
                      {"layers_y_start", trace.graphs.front().layers_y()},
                      {"layers_y_end", g_end.layers_y()},
                      {"end_max_speed_error_mps", speed_error},
                      {"end_max_lateral_speed_mps", lateral_speed},
                      {"end_max_layer_spacing_error_m", layer_error},
                      {"end_max_lateral_average_error_m", average_error},
                      {"target_layer_spacing_m", spacing},
                      {"max_off_road_m", trace.max_off_road},
                      {"certificate", cert_json},
                      {"certified_dwell_time_s", number_or_null(certified)},
                      {"certificate_status", cert_status},
                      {"measured_dwell_respects_certificate",
                       !std::isfinite(certified) || !std::isfinite(min_dwell) || min_dwell >= certified}};
    result.outputs.update(traffic::overlap_json(ov));
    result.success = true;
    result.status = trace.switches.empty() ? "simulated with a fixed graph" : "simulated with switching graphs";
    return result;
  }

 private:
  Setup s_;
};

std::unique_ptr<Experiment> parse(const ConfigTable& root) {
  Setup s;
  s.config = traffic::read_traffic_config(root);
  if (auto c = root.optional_table("certificate")) {
    s.certify = true;
    s.certificate = read_certificate_options(*c);
  }
  return std::make_unique<LaneLessExperiment>(std::move(s));
}

}  // namespace

ExperimentKind traffic_lane_less_kind() {
  return {"traffic_lane_less",
          "Thesis 8.4 (cases S1, S3; Figs. 8.2-8.3, 8.9): lane-less traffic with CGAL cones, "
          "Algorithm 7.2.1 layers, X/Y models, switching graphs and a Theorem 12 certificate",
          parse, "traffic_lane_less.py"};
}

}  // namespace mast::experiments
