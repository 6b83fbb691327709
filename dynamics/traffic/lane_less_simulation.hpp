#pragma once
// Simulation of lane-less traffic with influence graphs rebuilt as the vehicles move (thesis
// 8.2).
//
// Every `step` seconds the cones and Algorithm 7.2.1 are recomputed from the current positions
// (modelled vehicles from the state, unmodelled ones from their tracks); in between the graph
// is held and the model is integrated with `substeps` RK4 steps (the unmodelled vehicles and
// the pseudo-leader move during the step). The graph switches when a modelled vehicle's
// neighbour set (Y or X) changes; with hysteresis `min_hold` > 0 a new graph is only adopted
// once the current one has been kept that long (a dwell time enforced by the drivers), and
// otherwise the current edges are kept. Weights follow the distances at every update
// (`reweight_every_step`, 8.4 item 1) or stay as they were at the last switch, which makes the
// run a switched linear system with one matrix per interval (Theorem 12).
// `fixed_graph` keeps the graph of t = 0 throughout: the homogeneous model of 7.3.
//
// Collisions: at every graph update and at the end the footprints are checked for overlaps and
// their smallest separation (footprint_overlaps.hpp), scanning in the order along the road.
//
// Unmodelled vehicles follow a track (time samples of x and y, linear in between, velocity the
// slope, the end velocity beyond the last sample) or, without one, their scene velocity.
#include <limits>
#include <vector>

#include "mast/dynamics/traffic/footprint_overlaps.hpp"
#include "mast/dynamics/traffic/influence_graphs.hpp"
#include "mast/dynamics/traffic/lane_less_model.hpp"
#include "mast/dynamics/traffic/traffic_scene.hpp"
#include "mast/dynamics/traffic/visibility_cones.hpp"

namespace mast::dynamics::traffic {

struct UnmodelledTrack {
  int vehicle = -1;                // id in the scene (must be unmodelled)
  std::vector<double> t, x, y;     // s, m, m; t strictly increasing, at least one sample
};

/// Position and velocity of an unmodelled vehicle at time t from its track (linear between
/// samples, the end segment's velocity beyond either end, at rest for a single sample).
void track_state(const UnmodelledTrack& track, double t, Vehicle& v);

struct LaneLessOptions {
  ConeOptions cones;
  FreeVehicles free_vehicles = FreeVehicles::error;
  double min_distance = 0.1;  // m, floor of the distances in the weights
  LaneLessGains<double> gains;
  // m, a_0^y at t = 0; NaN: g_y + k~ v_y0 ahead of the foremost modelled vehicle (its rest).
  double leader_y0 = std::numeric_limits<double>::quiet_NaN();
  double duration = 12;        // s
  double step = 0.1;           // s, graph update period
  int substeps = 1;            // RK4 steps per update
  double output_interval = 0.1;  // s, a multiple of step; 0: first and last state only
  bool fixed_graph = false;
  double min_hold = 0;         // s, hysteresis
  bool reweight_every_step = true;
  bool keep_graphs = false;    // store the graph of every interval (for figures, certificates)
  // Threads for the cone graphs and the model's right-hand side (0: one per core); the run is
  // the same, bit for bit, for any number.
  int threads = 0;
  // m, skin of the cones' Verlet lists (visibility_cones.hpp); 0: every candidate search from
  // scratch. The graphs are the same either way.
  double cone_skin = 0;
};

struct TrafficSample {
  double t = 0;
  double leader_y = 0;
  std::vector<Vehicle> vehicles;  // positions and velocities at t (all vehicles)
};

struct GraphSwitchRecord {
  double t = 0;               // s
  std::vector<int> changed;   // modelled vehicles whose neighbour set changed
};

struct LaneLessTrace {
  std::vector<TrafficSample> samples;
  std::vector<GraphSwitchRecord> switches;
  std::vector<double> interval_start;   // s, start of every graph interval (first: 0)
  std::vector<InfluenceGraphs> graphs;  // graph of every interval when keep_graphs
  std::vector<int> modelled;            // ids in state order
  long updates = 0;                     // graph updates performed
  long vehicle_updates = 0;             // updates x modelled vehicles
  int held_switches = 0;                // changes postponed by min_hold
  double max_off_road = 0;              // m, largest reach of a footprint beyond an edge
  OverlapRecord overlaps;               // footprint overlaps at the updates and at the end
  long cone_list_rebuilds = 0;          // Verlet-list rebuilds (cone_skin > 0)
  int threads = 1;                      // threads used
};

/// Throws std::invalid_argument naming the option (or the scene's vehicle or track) that is out
/// of range.
void validate_lane_less(const TrafficScene& scene, const std::vector<UnmodelledTrack>& tracks,
                        const LaneLessOptions& options);

/// a_0^y, the pseudo-leader at t = 0: options.leader_y0, or where that is NaN, g_y + k~ v_y0
/// ahead of the foremost modelled vehicle (ahead of y = 0 when none is modelled).
double initial_leader_y(const TrafficScene& scene, const LaneLessOptions& options);

/// The graph updates of a run (duration / step, rounded up) and the updates from one sample to
/// the next (0: the first and last state only).
struct LaneLessUpdates {
  long updates = 0;
  long every = 0;
};
LaneLessUpdates lane_less_updates(const LaneLessOptions& options);

/// Throws std::invalid_argument naming the option (or the scene's vehicle) that is out of
/// range, and the influence-graph errors of Algorithm 7.2.1 with the time they occur.
LaneLessTrace simulate_lane_less(const TrafficScene& scene,
                                 const std::vector<UnmodelledTrack>& tracks,
                                 const LaneLessOptions& options);

}  // namespace mast::dynamics::traffic
