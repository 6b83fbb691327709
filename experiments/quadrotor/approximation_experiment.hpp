#pragma once
// Thesis 3.3.2, measured: the quadrotor flown by an outer loop (PD (3.15)-(3.16) or time-optimal
// (3.19)-(3.20)) against a double integrator x'' = k_eff theta_cmd fed the SAME command sequence,
// for several angle limits beta. k_eff = g per radian is the first-order gain of (3.11)/(3.17).
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind quadrotor_approximation_kind();

}  // namespace mast::experiments
