#include "experiments/runner/experiment.hpp"
#include "experiments/time_optimal/grid_experiment.hpp"

namespace mast::experiments {

const std::vector<ExperimentKind>& experiment_kinds() {
  static const std::vector<ExperimentKind> kinds = {time_optimal_grid_kind()};
  return kinds;
}

}  // namespace mast::experiments
