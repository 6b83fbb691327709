#pragma once
// A SUMO scene for the traffic_fit_sumo kind: a straight one-way road along +x with lanes of
// one width spread about y = 0, optionally a stretch at a lower speed limit (a bottleneck: the
// vehicles brake into it and accelerate out of it, which is what makes car-following
// parameters identifiable), and one inflow of a mix of vehicle types, run with SUMO's sublane
// model. The files SUMO needs are written from the settings; netconvert and sumo run in a
// folder; SUMO's statistics and its floating-car output (FCD) are read back.
//
// Config ([scene], [[scene.vehicle_type]], [sumo]; units in the key names):
//   [scene]   road_length_m (1500), lanes (2), lane_width_m (4), speed_limit_mps (13.89),
//             bottleneck_start_m (600), bottleneck_length_m (200; 0: none),
//             bottleneck_speed_mps (6), inflow_veh_per_h (1800), inflow_begin_s (0),
//             inflow_end_s (100), duration_s (220), step_s (0.1), lateral_resolution_m (0.8:
//             SUMO's sublane width; 0: no sublanes, with LC2013), seed (1), margin_m (0.5: the fit's road frame has its
//             edges this far outside SUMO's road, so a footprint touching SUMO's edge is inside)
//   [[scene.vehicle_type]]  id, vclass ("passenger"), share (> 0, of the inflow), length_m,
//             width_m, min_gap_m, accel_mps2, decel_mps2, tau_s, sigma (Krauss's driver
//             imperfection, in [0, 1]), max_speed_mps, speed_deviation (relative spread of the
//             drivers' speed factors); omitted: a car (0.7) and a motorcycle (0.3)
//   [sumo]    car_follow_model ("Krauss" or "IDM"), lane_change_model ("SL2015" with
//             sublanes, "LC2013" without), sumo
//             ("sumo": the binary, found on PATH), netconvert ("netconvert")
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "mast/experiments/config/config_table.hpp"
#include "mast/fitting/traffic_data/fcd_reader.hpp"

namespace mast::experiments::traffic_fit {

struct SumoVehicleType {
  std::string id;                  // SUMO's vType id; the class name in the fit
  std::string vclass = "passenger";
  double share = 1;                // of the inflow (the shares are normalised by SUMO)
  double length = 4.5, width = 1.8, min_gap = 2.0;  // m
  double accel = 2.6, decel = 4.5;  // m/s^2
  double tau = 1.0;                 // s, desired time headway
  double sigma = 0.5;               // Krauss's driver imperfection
  double max_speed = 13.89;         // m/s
  double speed_deviation = 0.1;     // relative standard deviation of the speed factor
};

struct SumoScene {
  double road_length = 1500, lane_width = 4;  // m
  int lanes = 2;
  double speed_limit = 13.89;  // m/s
  double bottleneck_start = 600, bottleneck_length = 200, bottleneck_speed = 6;  // m, m, m/s
  double inflow_per_hour = 1800, inflow_begin = 0, inflow_end = 100;  // veh/h, s, s
  double duration = 220, step = 0.1, lateral_resolution = 0.8;        // s, s, m
  std::uint64_t seed = 1;
  double margin = 0.5;  // m
  std::vector<SumoVehicleType> types;
  std::string car_follow_model = "Krauss", lane_change_model = "SL2015";
  std::string sumo = "sumo", netconvert = "netconvert";

  double road_width() const { return lanes * lane_width; }
};

/// Reads the tables above. Throws InputError naming the file, key, value and limit (e.g. a
/// bottleneck that leaves the road, an inflow that ends after the run, a type id used twice).
SumoScene read_sumo_scene(const ConfigTable& root);
nlohmann::json to_json(const SumoScene& scene);

/// The files of the scene by name: road.nod.xml, road.edg.xml, routes.rou.xml, scene.sumocfg
/// (which names road.net.xml, made by netconvert from the first two).
std::vector<std::pair<std::string, std::string>> sumo_scene_files(const SumoScene& scene);

/// Empty when the sumo and netconvert binaries are found, else a sentence saying which is
/// missing and how to install it.
std::string sumo_missing(const SumoScene& scene);

struct SumoRun {
  std::filesystem::path fcd;  // the floating-car output
  std::string version;        // "1.15.0"
  long loaded = 0, inserted = 0, collisions = 0, emergency_stops = 0, teleports = 0;
  double sumo_s = 0;  // wall time of netconvert and sumo
};

/// Writes the scene into `dir` (which must exist), runs netconvert and sumo there and reads
/// SUMO's statistics. Throws std::runtime_error with the failing command and the end of its
/// log when either exits with an error.
SumoRun run_sumo(const SumoScene& scene, const std::filesystem::path& dir);

/// The FCD reader's options for the scene: the road frame (left edge `margin` outside SUMO's
/// road, travel along +x) and every type's length and width.
fitting::FcdOptions fcd_options(const SumoScene& scene);

}  // namespace mast::experiments::traffic_fit
