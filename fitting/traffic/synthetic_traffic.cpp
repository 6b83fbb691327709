#include "mast/fitting/traffic/synthetic_traffic.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace mast::fitting {

namespace tr = dynamics::traffic;

SyntheticCase synthetic_case(const tr::TrafficScene& scene, const std::vector<tr::UnmodelledTrack>& tracks,
                             tr::LaneLessOptions o, const SyntheticOptions& noise, const std::string& name) {
  o.output_interval = o.step;
  o.min_hold = 0;
  o.fixed_graph = false;
  o.reweight_every_step = true;
  const tr::LaneLessTrace trace = tr::simulate_lane_less(scene, tracks, o);
  SyntheticCase out;
  problems::IdentificationCase& c = out.c;
  c.name = name;
  c.scene = scene;
  c.tracks = tracks;
  c.step = o.step;
  c.substeps = o.substeps;
  c.min_distance = o.min_distance;
  c.modelled = trace.modelled;
  c.leader_y0 = trace.samples.front().leader_y;
  c.sigma_x = noise.noise_x > 0 ? noise.noise_x : 1;
  c.sigma_y = noise.noise_y > 0 ? noise.noise_y : 1;
  // The graphs the simulation used: rebuilt from every sample but the last (min_hold = 0).
  std::vector<tr::TrafficScene> scenes;
  for (std::size_t k = 0; k + 1 < trace.samples.size(); ++k) {
    tr::TrafficScene s = scene;
    s.vehicles = trace.samples[k].vehicles;
    scenes.push_back(std::move(s));
  }
  c.graphs = problems::observed_graphs(scenes, o.step, o.cones, o.free_vehicles, c.leader_y0,
                                       o.gains.v_y0, o.min_distance);
  const auto K = static_cast<Eigen::Index>(trace.samples.size()) - 1;
  const auto m = static_cast<Eigen::Index>(c.modelled.size());
  out.true_x.resize(K + 1, m);
  out.true_y.resize(K + 1, m);
  for (Eigen::Index k = 0; k <= K; ++k)
    for (Eigen::Index r = 0; r < m; ++r) {
      const auto& v = trace.samples[static_cast<std::size_t>(k)].vehicles[static_cast<std::size_t>(c.modelled[static_cast<std::size_t>(r)])];
      out.true_x(k, r) = v.x, out.true_y(k, r) = v.y;
    }
  std::mt19937_64 rng(noise.seed);
  std::normal_distribution<double> nx(0, noise.noise_x > 0 ? noise.noise_x : 0),
      ny(0, noise.noise_y > 0 ? noise.noise_y : 0);
  c.observed_x = out.true_x;
  c.observed_y = out.true_y;
  for (Eigen::Index k = 0; k <= K; ++k)
    for (Eigen::Index r = 0; r < m; ++r) {
      if (noise.noise_x > 0) c.observed_x(k, r) += nx(rng);
      if (noise.noise_y > 0) c.observed_y(k, r) += ny(rng);
    }
  // The case starts from the observed (noisy) positions; velocities stay the scene's.
  for (Eigen::Index r = 0; r < m; ++r) {
    auto& v = c.scene.vehicles[static_cast<std::size_t>(c.modelled[static_cast<std::size_t>(r)])];
    v.x = std::clamp(c.observed_x(0, r), v.width / 2, scene.road.width - v.width / 2);
    v.y = c.observed_y(0, r);
  }
  return out;
}

}  // namespace mast::fitting
