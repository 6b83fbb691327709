#pragma once
// A synthetic recording of car-following pairs for the batch identification's tests and
// benchmark: pair p is a leader replayed along a speed profile v0 + A sin(w t + phi) (drawn
// from the seed) and a follower driven by the lane-less model (dynamics/traffic/
// lane_less_simulation.hpp) with the known parameters of its class, starting at its target
// spacing g_y + k~ v0 behind the leader in the same lateral position. Pairs are `spacing`
// metres apart along the road, farther than any cone reaches, so each follower sees only its
// own leader, as in its simulation. Positions get independent Gaussian errors (the leaders'
// optionally); the velocity columns are the simulation's (a sensor's speeds), so the windows
// start from true velocities.
#include <cstdint>
#include <string>
#include <vector>

#include "mast/dynamics/traffic/visibility_cones.hpp"
#include "mast/fitting/traffic_data/trajectory_set.hpp"
#include "mast/problems/traffic/lane_less_identification.hpp"

namespace mast::fitting {

struct SyntheticClass {
  std::string name;
  problems::TrafficParameterValues truth;  // the follower's parameters
  double length = 4.5, width = 1.8;        // m, of the class's followers (leaders are cars)
};

struct SyntheticRecordingOptions {
  int pairs = 50;                 // pair p: leader id 2p, follower id 2p + 1, class p mod classes
  std::vector<SyntheticClass> classes;  // at least one
  double duration = 35;           // s
  double step = 0.1;              // s, sample and simulation step
  double spacing = 1000;          // m between pairs (> the cones' range plus a pair's drift)
  double road_width = 7.0;        // m
  double lateral = 3.5;           // m, the pairs' lateral position
  dynamics::traffic::ConeOptions cones;  // as the fit's [cases] (range_y finite)
  double noise_x = 0.05, noise_y = 0.1;  // m, standard deviations of the position errors
  // Leaders with the same errors. A case replays a leader from its positions, whose slope is its
  // speed, so position errors e become speed errors of about sqrt(2) e / step in the follower's
  // relative-speed term: errors in the variables, which bias the estimates (14 times the
  // position error at 0.1 s). false records the leaders exactly, for recovery tests.
  bool noisy_leaders = true;
  std::uint64_t seed = 1;
};

/// Throws std::invalid_argument for pairs < 1, no classes, or a simulation the model refuses.
TrajectorySet synthetic_recording(const SyntheticRecordingOptions& options);

}  // namespace mast::fitting
