#include "mast/solvers/nlp/result.hpp"

namespace mast::nlp {

std::string_view to_string(Status status) {
  switch (status) {
    case Status::Solved:
      return "solved";
    case Status::Acceptable:
      return "acceptable";
    case Status::Infeasible:
      return "infeasible";
    case Status::MaxIterations:
      return "max-iterations";
    case Status::MaxEvaluations:
      return "max-evaluations";
    case Status::MaxTime:
      return "max-time";
    case Status::Diverging:
      return "diverging";
    case Status::NumericalError:
      return "numerical-error";
    case Status::InvalidProblem:
      return "invalid-problem";
    case Status::Interrupted:
      return "interrupted";
    case Status::Failed:
      return "failed";
  }
  return "unknown";
}

}  // namespace mast::nlp
