#pragma once
// k_theta identification from simulated flight logs: seeded logs of the quadrotor
// (or of the identification model itself) with motion-capture or GPS sensing, each axis fitted by
// the NLP with Gauss-Newton standard errors; writes every estimate, the first log as a CSV in
// the documented schema (for `mast fit ktheta --log`), and the coverage of the 2-sigma
// intervals.
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

ExperimentKind k_theta_identification_kind();

}  // namespace mast::experiments
