#include "mast/experiments/traffic_fit/traffic_fit_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/fitting/traffic_data/trajectory_formats.hpp"
#include "mast/solvers/least_squares/least_squares_solver.hpp"
#include "mast/common/text.hpp"

namespace mast::experiments::traffic_fit {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const Range kAngle{0.0, 180.0, false, false};

std::vector<int> ids(const ConfigTable& t, const std::string& key) {
  std::vector<int> out;
  if (!t.has(key)) return out;
  const auto values = t.numbers(key, Range::any());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i] != std::floor(values[i])) t.fail_element(key, {i}, "is not an integer vehicle id");
    out.push_back(static_cast<int>(values[i]));
  }
  return out;
}

}  // namespace

problems::TrafficParameterValues read_parameter_values(const std::optional<ConfigTable>& t) {
  auto get = [&](const char* key, double fallback) {
    return t ? t->number_or(key, fallback, Range::non_negative()) : fallback;
  };
  problems::TrafficParameterValues v;
  auto& g = v.gains;
  g.k_x = get("k_x", 0.6);
  g.b_x = get("b_x", 1.4);
  g.k_y = get("k_y", 0.4);
  g.b_y = get("b_y", 1.2);
  g.g_y = get("g_y_m", 5.0);
  g.k_tilde = get("k_tilde_s", 0.0);
  g.m = get("m_per_s", 0.0);
  v.weight_exponent = get("weight_exponent", 1.0);
  g.v_y0 = get("v_y0_mps", 10.0);
  g.vx_smoothing = get("vx_smoothing_mps", 0.05);
  return v;
}

std::vector<problems::TrafficParameter> read_free_parameters(const ConfigTable& fit) {
  std::vector<problems::TrafficParameter> out;
  const auto names = fit.strings("parameters");
  for (std::size_t i = 0; i < names.size(); ++i) {
    problems::TrafficParameter p{};
    try {
      p = problems::traffic_parameter(names[i]);
    } catch (const std::invalid_argument& e) {
      fit.fail_element("parameters", {i}, e.what());
    }
    for (auto q : out)
      if (q == p) fit.fail_element("parameters", {i}, "is named twice");
    out.push_back(p);
  }
  return out;
}

// The reader options of [data] under the keys of trajectory_formats.hpp; a key of another
// format is an error naming the formats it belongs to. road_width_m is read by the caller for
// every format (the cases' road width) and passed on to the readers that take one.
static void read_reader_options(const ConfigTable& data, fitting::TrajectoryFormat format, double road_width,
                         fitting::TrajectoryReaderOptions& options) {
  using fitting::OptionKind;
  const auto& own = fitting::reader_option_keys(format);
  for (const auto& name : fitting::trajectory_format_names()) {
    for (const auto& key : fitting::reader_option_keys(fitting::trajectory_format_from_name(name))) {
      if (key.name == "road_width_m" || !data.has(key.name)) continue;
      if (std::none_of(own.begin(), own.end(), [&](const auto& k) { return k.name == key.name; })) {
        std::vector<std::string> formats;
        for (auto f : fitting::formats_with_option(key.name)) formats.push_back(common::join({"", fitting::to_string(f), ""}, "\""));
        data.fail(key.name, "is for format = " + common::join(formats, " or ") + " only");
      }
    }
  }
  for (const auto& key : own) {
    const bool given = key.name == "road_width_m" ? road_width > 0 : data.has(key.name);
    if (!given) continue;
    fitting::ReaderOptionValue value;
    if (key.name == "road_width_m") value = road_width;
    else if (key.kind == OptionKind::number) value = data.number(key.name, Range::any());
    else if (key.kind == OptionKind::integer) value = static_cast<double>(data.integer(key.name, Range::any()));
    else if (key.kind == OptionKind::text) value = data.string(key.name);
    else if (key.kind == OptionKind::texts) value = data.strings(key.name);
    else value = data.numbers(key.name, Range::any());
    try {
      fitting::set_reader_option(options, format, key.name, value);
    } catch (const std::invalid_argument& e) {
      data.fail(key.name, e.what());
    }
  }
}

namespace {

// Every table but [data], for a recording already read.
TrafficFitConfig read_with_data(const ConfigTable& root, fitting::TrajectorySet set, std::string source,
                                std::string format, double road_width);

}  // namespace

TrafficFitConfig read_traffic_fit_config(const ConfigTable& root, const std::string& data_override,
                                         const std::string& format_override) {
  const ConfigTable data = root.table("data");
  std::string file = data.string("file");
  std::string format_name = data.choice("format", fitting::trajectory_format_names());
  if (!format_override.empty()) {
    try {
      fitting::trajectory_format_from_name(format_override);
    } catch (const std::invalid_argument& e) {
      throw InputError("--format " + format_override + ": " + e.what());
    }
    format_name = format_override;
  }
  const fitting::TrajectoryFormat format = fitting::trajectory_format_from_name(format_name);
  std::filesystem::path path = std::filesystem::path(root.source_name()).parent_path() / file;
  if (!data_override.empty()) path = data_override;
  const double road_width = data.number_or("road_width_m", 0.0, Range::non_negative());
  fitting::TrajectoryReaderOptions options;
  read_reader_options(data, format, road_width, options);
  fitting::TrajectorySet set;
  try {
    set = fitting::read_trajectory_data(format, path, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  record_data_file(path);  // its hash goes into provenance
  return read_with_data(root, std::move(set), path.string(), format_name, road_width);
}

TrafficFitConfig read_traffic_fit_config(const ConfigTable& root, fitting::TrajectorySet data,
                                         const std::string& source, const std::string& format) {
  if (root.has("data")) root.fail("data", "is not read: this kind makes its own recording");
  return read_with_data(root, std::move(data), source, format, 0.0);
}

namespace {

TrafficFitConfig read_with_data(const ConfigTable& root, fitting::TrajectorySet set, std::string source,
                                std::string format, double road_width) {
  TrafficFitConfig c;
  c.format = std::move(format);
  c.source = std::move(source);
  c.data = set;

  const auto cases = root.optional_table("cases");
  fitting::CaseOptions base;
  base.road_width = road_width;
  if (cases) {
    base.step = cases->number_or("step_s", 0.1, Range::positive());
    base.cones.aov_y = cases->number_or("aov_y_deg", 60.0, kAngle) * M_PI / 180;
    base.cones.aov_x = cases->number_or("aov_x_deg", 120.0, kAngle) * M_PI / 180;
    base.cones.range_y = cases->number_or("range_y_m", 100.0, Range::positive());
    if (!std::isfinite(base.cones.range_y))
      cases->fail("range_y_m", "must be finite: the pseudo-leader is placed beyond it");
    base.cones.range_x = cases->number_or("range_x_m", kInf, Range::positive());
    base.min_distance = cases->number_or("min_distance_m", 0.1, Range::positive());
    base.sigma_x = cases->number_or("sigma_x_m", 1.0, Range::positive());
    base.sigma_y = cases->number_or("sigma_y_m", 1.0, Range::positive());
  } else {
    base.cones.range_y = 100;
  }
  auto windows = [&](const std::string& key, std::vector<fitting::WindowCase>& into, bool required) {
    const auto list = root.has(key) ? root.tables(key) : std::vector<ConfigTable>{};
    if (required && list.empty()) root.fail(key, "needs at least one [[" + key + "]] window");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const ConfigTable& w = list[i];
      fitting::CaseOptions o = base;
      const std::string name = w.string_or("name", key + " " + std::to_string(i + 1));
      o.t0 = w.number("t0_s", Range::any());
      o.duration = w.number("duration_s", Range::positive());
      o.replayed = ids(w, "replayed");
      o.only = ids(w, "only");
      o.modelled = ids(w, "modelled");
      try {
        into.push_back(fitting::make_window_case(set, o, name));
      } catch (const std::invalid_argument& e) {
        w.fail("t0_s", e.what());
      }
    }
  };
  windows("calibration", c.calibration, !root.has("batch"));
  windows("validation", c.validation, false);

  c.cases = base;
  const ConfigTable fit = root.table("fit");
  c.setup.free = read_free_parameters(fit);
  const std::vector<std::string> known = solvers::least_squares_solver_names();
  c.solver = fit.choice_or("solver", "ceres", known);
  std::vector<std::string> compare = known;
  compare.emplace_back();  // "" for none
  c.compare_solver = fit.choice_or("compare_solver", "nlopt-bobyqa", compare);
  c.starts = static_cast<int>(fit.integer_or("starts", 1, Range::between(1, 1000)));
  c.seed = static_cast<std::uint64_t>(fit.integer_or("seed", 1, Range::non_negative()));
  c.setup.fit_initial_state = fit.boolean_or("fit_initial_state", false);
  c.idm = fit.boolean_or("idm", true);
  if (c.setup.free.empty() && !c.setup.fit_initial_state) fit.fail("parameters", "is empty: nothing to estimate");
  const auto start = root.optional_table("start");
  c.setup.fixed = read_parameter_values(start);

  nlohmann::json& in = c.inputs_json;
  in["data"] = {{"file", c.source}, {"format", c.format}, {"vehicles", set.vehicles.size()}};
  in["cases"] = {{"step_s", base.step}, {"aov_y_deg", base.cones.aov_y * 180 / M_PI},
                 {"aov_x_deg", base.cones.aov_x * 180 / M_PI}, {"range_y_m", base.cones.range_y},
                 {"sigma_x_m", base.sigma_x}, {"sigma_y_m", base.sigma_y}};
  auto describe = [](const std::vector<fitting::WindowCase>& ws) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& w : ws)
      a.push_back({{"name", w.c.name}, {"steps", w.c.steps()}, {"modelled", w.c.modelled.size()},
                   {"vehicles", w.data_id.size()}, {"data_ids", w.data_id}, {"dropped", w.dropped}});
    return a;
  };
  in["calibration"] = describe(c.calibration);
  in["validation"] = describe(c.validation);
  std::vector<std::string> names;
  for (auto p : c.setup.free) names.push_back(problems::kTrafficParameterNames[static_cast<std::size_t>(p)]);
  in["fit"] = {{"parameters", names}, {"solver", c.solver}, {"compare_solver", c.compare_solver},
               {"starts", c.starts}, {"seed", c.seed}, {"fit_initial_state", c.setup.fit_initial_state},
               {"idm", c.idm}};
  const Eigen::VectorXd v = c.setup.fixed.as_vector();
  for (int i = 0; i < problems::kTrafficParameters; ++i)
    in["start"][problems::kTrafficParameterNames[static_cast<std::size_t>(i)]] = v(i);
  return c;
}

}  // namespace

}  // namespace mast::experiments::traffic_fit
