#include "mast/solvers/nlp/result.hpp"

namespace mast::solvers {

std::string_view to_string(Status status) {
  switch (status) {
    case Status::solved:
      return "solved";
    case Status::acceptable:
      return "acceptable";
    case Status::infeasible:
      return "infeasible";
    case Status::max_iterations:
      return "max-iterations";
    case Status::max_evaluations:
      return "max-evaluations";
    case Status::max_time:
      return "max-time";
    case Status::diverging:
      return "diverging";
    case Status::numerical_error:
      return "numerical-error";
    case Status::invalid_problem:
      return "invalid-problem";
    case Status::interrupted:
      return "interrupted";
    case Status::failed:
      return "failed";
  }
  return "unknown";
}

}  // namespace mast::solvers
