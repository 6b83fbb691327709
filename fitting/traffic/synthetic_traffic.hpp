#pragma once
// Synthetic identification data: a window simulated by the lane-less model with
// known parameters (dynamics/traffic/lane_less_simulation.hpp, graphs rebuilt every step), with
// independent Gaussian position errors of the camera's size added (thesis 8.3.2: a shake of 10
// and 12 pixels at 0.2 m per pixel, i.e. standard deviations of 2 m across and 2.4 m along the
// road). The case carries the graphs of the simulation itself: the study measures the
// estimator, not how well noisy positions reveal who follows whom.
#include <cstdint>

#include "mast/dynamics/traffic/lane_less_simulation.hpp"
#include "mast/problems/traffic/lane_less_identification.hpp"

namespace mast::fitting {

struct SyntheticOptions {
  double noise_x = 2.0, noise_y = 2.4;  // m, standard deviations of the position errors
  std::uint64_t seed = 1;               // of the noise
};

struct SyntheticCase {
  problems::IdentificationCase c;       // observations with noise
  Eigen::MatrixXd true_x, true_y;       // noise-free positions, (K + 1) x modelled
};

/// Simulates `scene` with `options` (its output_interval is set to its step, its min_hold to 0)
/// and turns the run into a case with the same step and graphs; sigma_x, sigma_y = the noise.
SyntheticCase synthetic_case(const dynamics::traffic::TrafficScene& scene,
                             const std::vector<dynamics::traffic::UnmodelledTrack>& tracks,
                             dynamics::traffic::LaneLessOptions options,
                             const SyntheticOptions& noise, const std::string& name);

}  // namespace mast::fitting
