#include "mast/experiments/traffic_fit/sumo_scene.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "mast/common/text.hpp"
#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/output_directory.hpp"

namespace mast::experiments::traffic_fit {

namespace fs = std::filesystem;
using common::shortest;

namespace {

std::vector<SumoVehicleType> default_types() {
  SumoVehicleType car;
  car.id = "car";
  car.share = 0.7;
  SumoVehicleType moto;
  moto.id = "moto";
  moto.vclass = "motorcycle";
  moto.share = 0.3;
  moto.length = 2.0;
  moto.width = 0.8;
  moto.min_gap = 1.5;
  moto.accel = 3.0;
  moto.decel = 6.0;
  moto.tau = 0.8;
  moto.max_speed = 16.0;
  return {car, moto};
}

SumoVehicleType read_type(const ConfigTable& t) {
  SumoVehicleType v;
  v.id = t.string("id");
  if (v.id.empty() || v.id.find_first_of("\"<>&' =") != std::string::npos)
    t.fail("id", "must be a non-empty name without spaces, quotes, '=', '<', '>' or '&'");
  v.vclass = t.choice_or("vclass", "passenger",
                         {"passenger", "motorcycle", "moped", "bicycle", "taxi", "bus", "truck", "delivery", "evehicle"});
  v.share = t.number("share", Range::positive());
  v.length = t.number("length_m", Range::positive());
  v.width = t.number("width_m", Range::positive());
  v.min_gap = t.number_or("min_gap_m", 2.0, Range::non_negative());
  v.accel = t.number_or("accel_mps2", 2.6, Range::positive());
  v.decel = t.number_or("decel_mps2", 4.5, Range::positive());
  v.tau = t.number_or("tau_s", 1.0, Range::positive());
  v.sigma = t.number_or("sigma", 0.5, Range::between(0, 1));
  v.max_speed = t.number_or("max_speed_mps", 13.89, Range::positive());
  v.speed_deviation = t.number_or("speed_deviation", 0.1, Range::between(0, 1));
  return v;
}

// The path of a program: as given when it names a file, else the first match on PATH; empty when
// there is none.
fs::path find_program(const std::string& name) {
  auto runnable = [](const fs::path& p) { return fs::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0; };
  // Absolute: the programs run from the scene's folder.
  if (name.find('/') != std::string::npos) return runnable(name) ? fs::absolute(name) : fs::path();
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && runnable(fs::path(dir) / name)) return fs::absolute(fs::path(dir) / name);
  return {};
}

// A file's text, empty when it cannot be read (a log SUMO did not write).
std::string read_text(const fs::path& file) { return read_file(file).value_or(""); }

// The last `lines` lines of a log, for error messages.
std::string tail(const std::string& text, int lines) {
  std::size_t at = text.size();
  for (int k = 0; k <= lines && at > 0; ++k) {
    const std::size_t nl = text.rfind('\n', at - 1);
    if (nl == std::string::npos) return text;
    at = nl;
  }
  return text.substr(at + 1);
}

// Runs `command` in `dir` with its output in `log`; throws with the log's end on failure.
void run_in(const fs::path& dir, const std::string& command, const fs::path& log) {
  const std::string cmd =
      "cd " + common::shell_quote(dir.string()) + " && " + command + " > " + common::shell_quote(log.string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    throw std::runtime_error("SUMO step failed (exit " + std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : rc) +
                             "): " + command + "\n" + tail(read_text(log), 12));
  }
}

// The integer attribute `attribute` of the first <tag ...> in an XML text; -1 when absent.
long xml_count(const std::string& xml, const std::string& tag, const std::string& attribute) {
  const std::size_t at = xml.find("<" + tag + " ");
  if (at == std::string::npos) return -1;
  const std::size_t end = xml.find('>', at);
  const std::string element = xml.substr(at, end == std::string::npos ? std::string::npos : end - at);
  const std::size_t a = element.find(" " + attribute + "=\"");
  if (a == std::string::npos) return -1;
  return std::strtol(element.c_str() + a + attribute.size() + 3, nullptr, 10);
}

}  // namespace

SumoScene read_sumo_scene(const ConfigTable& root) {
  SumoScene s;
  const ConfigTable t = root.table("scene");
  s.road_length = t.number_or("road_length_m", s.road_length, Range::positive());
  s.lanes = static_cast<int>(t.integer_or("lanes", s.lanes, Range::between(1, 16)));
  s.lane_width = t.number_or("lane_width_m", s.lane_width, Range::positive());
  s.speed_limit = t.number_or("speed_limit_mps", s.speed_limit, Range::positive());
  s.bottleneck_start = t.number_or("bottleneck_start_m", s.bottleneck_start, Range::positive());
  s.bottleneck_length = t.number_or("bottleneck_length_m", s.bottleneck_length, Range::non_negative());
  s.bottleneck_speed = t.number_or("bottleneck_speed_mps", s.bottleneck_speed, Range::positive());
  if (s.bottleneck_length > 0 && !(s.bottleneck_start + s.bottleneck_length < s.road_length))
    t.fail("bottleneck_length_m", "ends at " + shortest(s.bottleneck_start + s.bottleneck_length) +
                                      " m, which must be before the road's end (road_length_m = " +
                                      shortest(s.road_length) + " m)");
  s.inflow_per_hour = t.number_or("inflow_veh_per_h", s.inflow_per_hour, Range::positive());
  s.inflow_begin = t.number_or("inflow_begin_s", s.inflow_begin, Range::non_negative());
  s.inflow_end = t.number_or("inflow_end_s", s.inflow_end, Range::positive());
  if (!(s.inflow_end > s.inflow_begin))
    t.fail("inflow_end_s", "must be after inflow_begin_s (" + shortest(s.inflow_begin) + " s)");
  s.duration = t.number_or("duration_s", s.duration, Range::positive());
  if (s.inflow_end > s.duration)
    t.fail("inflow_end_s", "is after the run's end (duration_s = " + shortest(s.duration) + " s)");
  s.step = t.number_or("step_s", s.step, Range{0.0, 1.0, false, true});
  s.lateral_resolution = t.number_or("lateral_resolution_m", s.lateral_resolution, Range::non_negative());
  if (s.lateral_resolution > s.lane_width)
    t.fail("lateral_resolution_m", "is wider than a lane (lane_width_m = " + shortest(s.lane_width) + " m)");
  s.seed = static_cast<std::uint64_t>(t.integer_or("seed", 1, Range::between(0, 2147483647)));
  s.margin = t.number_or("margin_m", s.margin, Range::non_negative());
  if (t.has("vehicle_type")) {
    const auto list = t.tables("vehicle_type");
    for (const auto& v : list) {
      s.types.push_back(read_type(v));
      for (std::size_t k = 0; k + 1 < s.types.size(); ++k)
        if (s.types[k].id == s.types.back().id) v.fail("id", "is the id of an earlier [[scene.vehicle_type]]");
      if (s.types.back().width > s.lane_width)
        v.fail("width_m", "is wider than a lane (lane_width_m = " + shortest(s.lane_width) + " m)");
    }
    if (s.types.empty()) t.fail("vehicle_type", "needs at least one [[scene.vehicle_type]]");
  } else {
    s.types = default_types();
  }
  if (const auto sumo = root.optional_table("sumo")) {
    s.car_follow_model = sumo->choice_or("car_follow_model", s.car_follow_model, {"Krauss", "IDM"});
    s.lane_change_model = sumo->choice_or("lane_change_model", s.lane_change_model, {"SL2015", "LC2013"});
    // SUMO refuses LC2013 with sublanes, and SL2015 without them.
    if (s.lane_change_model == "LC2013" && s.lateral_resolution > 0)
      sumo->fail("lane_change_model", "needs [scene] lateral_resolution_m = 0 (no sublanes; it is " +
                                          shortest(s.lateral_resolution) + " m)");
    if (s.lane_change_model == "SL2015" && s.lateral_resolution == 0)
      sumo->fail("lane_change_model", "needs sublanes: [scene] lateral_resolution_m > 0 (it is 0)");
    s.sumo = sumo->string_or("sumo", s.sumo);
    s.netconvert = sumo->string_or("netconvert", s.netconvert);
  }
  return s;
}

nlohmann::json to_json(const SumoScene& s) {
  nlohmann::json types = nlohmann::json::array();
  for (const auto& v : s.types)
    types.push_back({{"id", v.id}, {"vclass", v.vclass}, {"share", v.share}, {"length_m", v.length},
                     {"width_m", v.width}, {"min_gap_m", v.min_gap}, {"accel_mps2", v.accel},
                     {"decel_mps2", v.decel}, {"tau_s", v.tau}, {"sigma", v.sigma},
                     {"max_speed_mps", v.max_speed}, {"speed_deviation", v.speed_deviation}});
  return {{"road_length_m", s.road_length},
          {"lanes", s.lanes},
          {"lane_width_m", s.lane_width},
          {"speed_limit_mps", s.speed_limit},
          {"bottleneck_start_m", s.bottleneck_start},
          {"bottleneck_length_m", s.bottleneck_length},
          {"bottleneck_speed_mps", s.bottleneck_speed},
          {"inflow_veh_per_h", s.inflow_per_hour},
          {"inflow_begin_s", s.inflow_begin},
          {"inflow_end_s", s.inflow_end},
          {"duration_s", s.duration},
          {"step_s", s.step},
          {"lateral_resolution_m", s.lateral_resolution},
          {"seed", s.seed},
          {"margin_m", s.margin},
          {"vehicle_types", types},
          {"car_follow_model", s.car_follow_model},
          {"lane_change_model", s.lane_change_model}};
}

std::vector<std::pair<std::string, std::string>> sumo_scene_files(const SumoScene& s) {
  // Edges: before, inside and after the bottleneck (one edge when there is none).
  std::vector<std::pair<double, double>> edges;  // (end x, speed limit)
  if (s.bottleneck_length > 0) {
    edges = {{s.bottleneck_start, s.speed_limit},
             {s.bottleneck_start + s.bottleneck_length, s.bottleneck_speed},
             {s.road_length, s.speed_limit}};
  } else {
    edges = {{s.road_length, s.speed_limit}};
  }
  std::ostringstream nod, edg, rou, cfg;
  nod << "<nodes>\n    <node id=\"n0\" x=\"0\" y=\"0\" type=\"priority\"/>\n";
  edg << "<edges>\n";
  std::string route;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    nod << "    <node id=\"n" << k + 1 << "\" x=\"" << shortest(edges[k].first) << "\" y=\"0\" type=\"priority\"/>\n";
    edg << "    <edge id=\"e" << k << "\" from=\"n" << k << "\" to=\"n" << k + 1 << "\" numLanes=\"" << s.lanes
        << "\" width=\"" << shortest(s.lane_width) << "\" speed=\"" << shortest(edges[k].second)
        << "\" spreadType=\"center\"/>\n";
    route += (k ? " e" : "e") + std::to_string(k);
  }
  nod << "</nodes>\n";
  edg << "</edges>\n";
  rou << "<routes>\n    <vTypeDistribution id=\"mix\">\n";
  for (const auto& v : s.types) {
    rou << "        <vType id=\"" << v.id << "\" vClass=\"" << v.vclass << "\" probability=\"" << shortest(v.share)
        << "\" length=\"" << shortest(v.length) << "\" width=\"" << shortest(v.width) << "\" minGap=\""
        << shortest(v.min_gap) << "\" accel=\"" << shortest(v.accel) << "\" decel=\"" << shortest(v.decel)
        << "\" tau=\"" << shortest(v.tau) << "\" sigma=\"" << shortest(v.sigma) << "\" maxSpeed=\""
        << shortest(v.max_speed) << "\" speedFactor=\"normc(1," << shortest(v.speed_deviation)
        << ",0.5,1.5)\" carFollowModel=\"" << s.car_follow_model << "\" laneChangeModel=\"" << s.lane_change_model
        << "\" latAlignment=\"arbitrary\"/>\n";
  }
  rou << "    </vTypeDistribution>\n    <route id=\"road\" edges=\"" << route << "\"/>\n"
      << "    <flow id=\"f\" type=\"mix\" route=\"road\" begin=\"" << shortest(s.inflow_begin) << "\" end=\""
      << shortest(s.inflow_end) << "\" vehsPerHour=\"" << shortest(s.inflow_per_hour)
      << "\" departLane=\"random\" departPosLat=\"random\" departSpeed=\"desired\"/>\n</routes>\n";
  cfg << "<configuration>\n"
      << "    <input>\n        <net-file value=\"road.net.xml\"/>\n        <route-files value=\"routes.rou.xml\"/>\n"
      << "    </input>\n"
      << "    <output>\n        <fcd-output value=\"fcd.xml\"/>\n        <statistic-output value=\"statistics.xml\"/>\n"
      << "    </output>\n"
      << "    <time>\n        <begin value=\"0\"/>\n        <end value=\"" << shortest(s.duration) << "\"/>\n"
      << "        <step-length value=\"" << shortest(s.step) << "\"/>\n    </time>\n"
      << (s.lateral_resolution > 0 ? "    <processing>\n        <lateral-resolution value=\"" +
                                         shortest(s.lateral_resolution) + "\"/>\n    </processing>\n"
                                   : std::string())
      << "    <report>\n        <no-step-log value=\"true\"/>\n        <duration-log.statistics value=\"true\"/>\n"
      << "        <xml-validation value=\"never\"/>\n    </report>\n"
      << "    <random_number>\n        <seed value=\"" << s.seed << "\"/>\n    </random_number>\n"
      << "</configuration>\n";
  return {{"road.nod.xml", nod.str()}, {"road.edg.xml", edg.str()}, {"routes.rou.xml", rou.str()},
          {"scene.sumocfg", cfg.str()}};
}

std::string sumo_missing(const SumoScene& s) {
  std::vector<std::string> missing;
  for (const std::string& p : {s.sumo, s.netconvert})
    if (find_program(p).empty()) missing.push_back("'" + p + "'");
  if (missing.empty()) return {};
  return "SUMO is not installed: " + common::join(missing, " and ") +
         " not found on PATH (Debian: apt-get install sumo; scripts/install-deps.sh installs it)";
}

SumoRun run_sumo(const SumoScene& s, const fs::path& dir) {
  for (const auto& [name, text] : sumo_scene_files(s)) {
    std::ofstream out(dir / name);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
  }
  const auto t0 = std::chrono::steady_clock::now();
  run_in(dir,
         common::shell_quote(find_program(s.netconvert).string()) +
             " --node-files road.nod.xml --edge-files road.edg.xml --output-file road.net.xml"
             " --no-turnarounds true --offset.disable-normalization true --xml-validation never",
         dir / "netconvert.log");
  run_in(dir, common::shell_quote(find_program(s.sumo).string()) + " -c scene.sumocfg", dir / "sumo.log");
  SumoRun run;
  run.sumo_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.fcd = dir / "fcd.xml";
  const std::string log = read_text(dir / "sumo.log");
  const std::string marker = "Simulation version ";
  if (const std::size_t at = log.find(marker); at != std::string::npos)
    run.version = log.substr(at + marker.size(), log.find(' ', at + marker.size()) - at - marker.size());
  const std::string stats = read_text(dir / "statistics.xml");
  run.loaded = xml_count(stats, "vehicles", "loaded");
  run.inserted = xml_count(stats, "vehicles", "inserted");
  run.collisions = xml_count(stats, "safety", "collisions");
  run.emergency_stops = xml_count(stats, "safety", "emergencyStops");
  run.teleports = xml_count(stats, "teleports", "total");
  if (run.inserted < 0 || run.collisions < 0)
    throw std::runtime_error("SUMO wrote no statistics in " + (dir / "statistics.xml").string() + "\n" + tail(log, 12));
  return run;
}

fitting::FcdOptions fcd_options(const SumoScene& s) {
  fitting::FcdOptions o;
  o.road_origin = {0.0, s.road_width() / 2 + s.margin};  // lanes spread about y = 0: the left edge is at +W/2
  o.road_direction = {1.0, 0.0};
  o.road_width = s.road_width() + 2 * s.margin;
  for (const auto& v : s.types) {
    o.type_lengths[v.id] = v.length;
    o.type_widths[v.id] = v.width;
  }
  return o;
}

}  // namespace mast::experiments::traffic_fit
