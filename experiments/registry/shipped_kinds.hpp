#pragma once
// The experiment kinds mast ships, one per thesis experiment, in a stable order. This is the
// front door's registry: the command line and the Python module pass it to the harness
// (load_config, run_suite, run_sweep). A C++ user may append kinds of their own to a copy.
#include "mast/experiments/runner/experiment.hpp"

namespace mast::experiments {

const ExperimentKinds& shipped_experiment_kinds();

}  // namespace mast::experiments
