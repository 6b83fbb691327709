// Identification from data: k_theta from a flight log (thesis 3.3.3) and the trajectory readers
// of the traffic schema (thesis 8.3-8.4; docs/trajectory_schema.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <map>

#include "mast/fitting/k_theta/fit_k_theta.hpp"
#include "mast/fitting/traffic_data/trajectory_formats.hpp"
#include "mast/fitting/traffic_data/trajectory_set.hpp"
#include "python_convert.hpp"

namespace py = pybind11;

namespace mast::experiments::python {
namespace {

std::vector<double> as_vector(const py::handle& obj, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() != 1) throw py::value_error(what + ": must be a one-dimensional float array");
  return {a.data(), a.data() + a.size()};
}

py::dict k_theta(const py::handle& t, const py::handle& position, const py::handle& command,
                 const std::string& solver) {
  problems::KThetaAxisData data;
  data.t = as_vector(t, "t_s");
  data.position = as_vector(position, "position_m");
  data.command = as_vector(command, "command_rad");
  fitting::KThetaEstimate e;
  {
    py::gil_scoped_release release;
    e = fitting::fit_k_theta(data, solver);
  }
  py::dict out = result_dict(e.solve);
  out["k_theta_mps2_per_rad"] = e.k_theta;
  out["k_theta_stderr_mps2_per_rad"] = e.k_theta_stderr;
  out["lag_s"] = e.lag;
  out["lag_stderr_s"] = e.lag_stderr;
  out["rmse_m"] = e.rmse;
  out["rows"] = e.rows;
  out["parameters"] = to_numpy(e.parameters);
  out["stderrs"] = to_numpy(e.stderrs);
  out["parameter_names"] = std::vector<std::string>{"k_theta", "lag", "initial_position", "initial_velocity"};
  out["correlation"] = to_numpy(e.correlation);
  std::vector<std::string> flags;
  for (const solvers::ParameterFlag f : e.uncertainty.flags) flags.emplace_back(solvers::to_string(f));
  out["flags"] = flags;  // per parameter: none, at_bound, null_direction, relative_stderr
  return out;
}

py::dict set_dict(const fitting::TrajectorySet& set) {
  py::list vehicles;
  for (const auto& v : set.vehicles) {
    py::dict d;
    d["id"] = v.id;
    d["t_s"] = to_numpy(v.t);
    d["x_m"] = to_numpy(v.x);
    d["y_m"] = to_numpy(v.y);
    d["vx_mps"] = to_numpy(v.vx);
    d["vy_mps"] = to_numpy(v.vy);
    d["length_m"] = v.length;
    d["width_m"] = v.width;
    d["vehicle_class"] = v.vehicle_class;
    const auto i = static_cast<std::size_t>(v.id);
    if (v.id >= 0 && i < set.names.size()) d["name"] = set.names[i];
    vehicles.append(d);
  }
  py::dict out;
  out["source"] = set.source;
  out["road_width_m"] = set.road_width;
  out["class_names"] = set.class_names;
  out["names"] = set.names;
  out["vehicles"] = vehicles;
  return out;
}

py::dict read(const std::filesystem::path& path, const std::string& format_name, const py::dict& options) {
  fitting::TrajectoryFormat format;
  try {
    format = fitting::trajectory_format_from_name(format_name);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("read_trajectories: ") + e.what());
  }
  // Each format's own options (trajectory_formats.hpp): one meant for another format is an
  // error, not silently ignored.
  fitting::TrajectoryReaderOptions o;
  const auto& keys = fitting::reader_option_keys(format);
  for (const auto& [key_obj, value] : options) {
    const std::string key = py::str(key_obj);
    const auto k = std::find_if(keys.begin(), keys.end(), [&](const auto& x) { return x.name == key; });
    if (k == keys.end()) {
      throw py::value_error("read_trajectories: unknown option '" + key + "' for the " + format_name + " format");
    }
    fitting::ReaderOptionValue v;
    try {
      switch (k->kind) {
        case fitting::OptionKind::number:
        case fitting::OptionKind::integer: v = value.cast<double>(); break;
        case fitting::OptionKind::text: v = value.cast<std::string>(); break;
        case fitting::OptionKind::numbers:
        case fitting::OptionKind::integers: v = value.cast<std::vector<double>>(); break;
        case fitting::OptionKind::texts: v = value.cast<std::vector<std::string>>(); break;
      }
      fitting::set_reader_option(o, format, key, v);
    } catch (const py::cast_error&) {
      throw py::value_error("read_trajectories: option '" + key + "' = " + std::string(py::repr(value)) +
                            " has the wrong type (" + k->meaning + ")");
    } catch (const std::invalid_argument& e) {
      throw py::value_error("read_trajectories: option '" + key + "' = " + std::string(py::repr(value)) + ": " + e.what());
    }
  }
  fitting::TrajectorySet set;
  {
    py::gil_scoped_release release;
    set = fitting::read_trajectory_data(format, path, o);
  }
  return set_dict(set);
}

}  // namespace

void bind_fitting(py::module_& m) {
  m.def("fit_k_theta", &k_theta, py::arg("t_s"), py::arg("position_m"), py::arg("command_rad"),
        py::kw_only(), py::arg("solver") = "ceres",
        R"(k_theta (m/s^2 per rad) and the attitude lag (s) of one axis from a flight log: times t_s,
measured positions position_m (NaN where a row has no fix) and the attitude command command_rad in
force from each row to the next (the x axis with the pitch command, y with roll). Returns the
estimates with standard errors, the correlation of all four parameters and the solver result.)");
  m.def("read_trajectories", &read, py::arg("path"), py::kw_only(), py::arg("format") = "csv",
        py::arg("options") = py::dict(),
        R"(Reads a trajectory file into the traffic schema: a dict with source, road_width_m,
class_names, names (vehicle names by id, SUMO FCD only) and vehicles, a list of dicts (id, t_s,
x_m across the road, y_m along it, vx_mps, vy_mps, length_m, width_m, vehicle_class, and name
where the format names vehicles). format: 'csv' (mast's schema: id,t,x,y,...), 'fcdata'
(Treiber's follower files; options lane_width_m, lanes, follower_length_m, leader_length_m),
'songdo' (drone CSV; options road_section, fps_hz, road_width_m, margin_m), 'ngsim' (NGSIM
trajectories in feet; options location, frame_rate_hz, t_min_s, t_max_s, vehicle_classes),
'highd' (XX_tracks.csv with its meta files beside it; option driving_direction '2', '1' or
'both') or 'fcd' (SUMO FCD XML; options road_origin_m, road_direction, vehicle_length_m,
vehicle_width_m, vehicle_type_lengths_m ['TYPE=LENGTH', ...], road_width_m, margin_m).
Raises ValueError naming the file and line of malformed input.)");
}

}  // namespace mast::experiments::python
