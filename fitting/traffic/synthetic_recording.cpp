#include "mast/fitting/traffic/synthetic_recording.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"

namespace mast::fitting {

namespace tr = dynamics::traffic;

TrajectorySet synthetic_recording(const SyntheticRecordingOptions& o) {
  if (o.pairs < 1) throw std::invalid_argument("synthetic_recording: pairs must be >= 1");
  if (o.classes.empty()) throw std::invalid_argument("synthetic_recording: no class of follower given");
  TrajectorySet set;
  set.source = "synthetic recording";
  set.road_width = o.road_width;
  for (const auto& c : o.classes) set.class_names.push_back(c.name);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> speed(10, 15), amplitude(1, 3), period(8, 15), phase(0, 2 * M_PI);
  std::normal_distribution<double> nx(0, 1), ny(0, 1);
  const long K = std::lround(o.duration / o.step);
  for (int p = 0; p < o.pairs; ++p) {
    const SyntheticClass& cls = o.classes[static_cast<std::size_t>(p) % o.classes.size()];
    const double v0 = speed(rng), A = amplitude(rng), w = 2 * M_PI / period(rng), phi = phase(rng);
    const double y_leader = p * o.spacing;
    const auto& g = cls.truth.gains;
    tr::TrafficScene scene;
    scene.road.width = o.road_width;
    tr::Vehicle leader, follower;
    leader.x = follower.x = o.lateral;
    leader.y = y_leader;
    leader.vy = v0 + A * std::sin(phi);
    leader.modelled = false;
    follower.y = y_leader - (g.g_y + g.k_tilde * leader.vy);
    follower.vy = leader.vy;
    follower.length = cls.length, follower.width = cls.width;
    scene.vehicles = {leader, follower};
    tr::UnmodelledTrack track;
    track.vehicle = 0;
    for (long k = 0; k <= K + 1; ++k) {  // one sample beyond the end: the last step's velocity
      const double t = static_cast<double>(k) * o.step;
      track.t.push_back(t);
      track.x.push_back(o.lateral);
      track.y.push_back(y_leader + v0 * t + A / w * (std::cos(phi) - std::cos(w * t + phi)));
    }
    tr::LaneLessOptions lo;
    lo.cones = o.cones;
    lo.free_vehicles = tr::FreeVehicles::preferred_speed;  // as the fit's observed graphs
    lo.gains = g;
    lo.duration = static_cast<double>(K) * o.step;
    lo.step = o.step;
    lo.output_interval = o.step;
    // The pseudo-leader beyond every cone for the whole run (the pair drives at most 18 m/s), as
    // a case cut from the recording puts it: no follower ever weighs it.
    lo.leader_y0 = y_leader + o.cones.range_y + 1 + 18 * lo.duration;
    const tr::LaneLessTrace trace = tr::simulate_lane_less(scene, {track}, lo);
    for (int i = 0; i < 2; ++i) {
      VehicleTrajectory v;
      v.id = 2 * p + i;
      v.length = i == 0 ? leader.length : cls.length;
      v.width = i == 0 ? leader.width : cls.width;
      v.vehicle_class = i == 0 ? 0 : static_cast<int>(static_cast<std::size_t>(p) % o.classes.size());
      for (const auto& s : trace.samples) {
        const tr::Vehicle& sv = s.vehicles[static_cast<std::size_t>(i)];
        v.t.push_back(s.t);
        const double ex = o.noise_x * nx(rng), ey = o.noise_y * ny(rng);  // drawn for both: one stream
        const bool noisy = i == 1 || o.noisy_leaders;
        v.x.push_back(sv.x + (noisy ? ex : 0));
        v.y.push_back(sv.y + (noisy ? ey : 0));
        v.vx.push_back(sv.vx);
        v.vy.push_back(sv.vy);
      }
      set.vehicles.push_back(std::move(v));
    }
  }
  return set;
}

}  // namespace mast::fitting
