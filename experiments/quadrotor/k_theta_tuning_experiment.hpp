#pragma once
// Thesis 3.3.3, Fig. 3.4, automated on the quadrotor model: the tuning procedure from wrong
// initial gains, its verification from A1..A8 and B1..B8, what a wrong k_theta does (switches and
// overshoot against its relative error), and the NLP estimate from a motion-capture log of the
// same vehicle for comparison.
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind k_theta_tuning_kind();

}  // namespace mast::experiments
