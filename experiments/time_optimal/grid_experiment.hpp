#pragma once
// Thesis 3.3.3, Fig. 3.4: the k_theta tuning grid. From each start point A1..A8 (ring 1) and
// B1..B8 (ring 2) the time-optimal feedback law (3.19)-(3.20) drives a double integrator per axis
// to the origin; the run reports switches and times per point, against the closed form.
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind time_optimal_grid_kind();

}  // namespace mast::experiments
