#pragma once
// Config of the traffic_fit kind. Units in the key names.
//   [data]      file (relative to the config), format = any of trajectory_format_names()
//               ("csv", "fcdata", "songdo", "ngsim", "highd", "fcd"), road_width_m (omit: the
//               data's), and the reader options of that format under the keys of
//               fitting::reader_option_keys (units in the names; README and
//               docs/trajectory_schema.md list them), e.g. lane_width_m (fcdata), road_section,
//               fps_hz (songdo), location, t_min_s, t_max_s, vehicle_classes (ngsim),
//               driving_direction (highd), road_origin_m, road_direction, vehicle_length_m (fcd);
//               a key of another format is an error
//   [cases]     step_s (graph and sample step, default 0.1), aov_y_deg (default 60),
//               aov_x_deg (default 120), range_y_m (default 100), range_x_m (omit: unbounded),
//               min_distance_m (default 0.1), sigma_x_m, sigma_y_m (residual scales, default 1)
//   [[calibration]], [[validation]]  name, t0_s, duration_s, replayed = [data ids],
//               modelled = [data ids] (omit: every vehicle not replayed), only = [data ids]
//               (omit: every vehicle observed throughout the window takes part)
//   [fit]       parameters = names of problems::kTrafficParameterNames, solver (default
//               "ceres"; any solvers::least_squares_solver_names()), compare_solver (a derivative-free method run side by side, "" for
//               none; default "nlopt-bobyqa"), starts (default 1), seed, fit_initial_state
//               (default false), idm (IDM baseline, default true)
//   [start]     k_x, b_x (1/s^2, 1/s), k_y, b_y, g_y_m, k_tilde_s, m_per_s, weight_exponent,
//               v_y0_mps: start of the free parameters, value of the fixed ones
// Data errors (file:line:column from the readers) and windows that leave the data are
// InputErrors raised while reading the config, so a bad run writes nothing.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mast/experiments/config/config_table.hpp"
#include "mast/fitting/traffic/fit_lane_less.hpp"

namespace mast::experiments::traffic_fit {

struct TrafficFitConfig {
  std::string source;  // data file as read
  std::string format;
  std::vector<fitting::WindowCase> calibration, validation;
  problems::IdentificationSetup setup;
  std::string solver = "ceres", compare_solver = "nlopt-bobyqa";
  int starts = 1;
  std::uint64_t seed = 1;
  bool idm = true;
  nlohmann::json inputs_json;
  fitting::TrajectorySet data;  // the recording as read (the batch cuts its own windows)
  fitting::CaseOptions cases;   // [cases], without a window

  nlohmann::json inputs() const { return inputs_json; }
};

/// Reads the tables above; with a [batch] table (the traffic_fit_batch kind, which chooses a
/// window per vehicle) [[calibration]] is not required. `data_override` (non-empty) replaces [data] file, relative to the
/// working directory, and `format_override` (non-empty) its format.
TrafficFitConfig read_traffic_fit_config(const ConfigTable& root, const std::string& data_override,
                                         const std::string& format_override = {});

/// The same for a kind that makes its own recording (traffic_fit_sumo): `data`, read from
/// `source` in `format`, stands for the [data] table, which must be absent; the road width is the
/// data's.
TrafficFitConfig read_traffic_fit_config(const ConfigTable& root, fitting::TrajectorySet data,
                                         const std::string& source, const std::string& format);

/// [start] into values, the defaults above where a key (or the table) is missing (shared with
/// the identifiability study).
problems::TrafficParameterValues read_parameter_values(const std::optional<ConfigTable>& t);
/// [fit] parameters into the enum, failing at the key for an unknown or repeated name.
std::vector<problems::TrafficParameter> read_free_parameters(const ConfigTable& fit);

}  // namespace mast::experiments::traffic_fit
