#pragma once
// Thesis 5.6.5 on the quadrotor model: a follower quadrotor pursues a
// stationary leader with the min-max law (5.5)-(5.6) sampled every T_s (its outer loop runs at
// 1/T_s), with the latched PD hand-off within 0.1 m; for each T_s: consensus time, RMS deviation
// of the difference trajectory from the smallest T_s's, overshoot, and whether tracking failed.
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind quadrotor_sampling_limit_kind();

}  // namespace mast::experiments
