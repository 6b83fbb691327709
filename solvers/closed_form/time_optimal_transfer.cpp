// Input validation for the closed-form transfer: kept out of the hot path (the closed form is
// noexcept and unchecked), with messages that name the quantity, its value and the limit.
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

#include "mast/solvers/closed_form/time_optimal_transfer_per_axis.hpp"

namespace mast::solvers {

namespace {

[[noreturn]] void fail(const char* quantity, double value, const char* unit, const char* limit) {
  std::ostringstream msg;
  msg << "time-optimal transfer: " << quantity << " = " << value << " " << unit << " is invalid; "
      << limit;
  throw std::invalid_argument(msg.str());
}

}  // namespace

void validate_transfer_inputs(double x0, double v0, double xf, double vf, double a) {
  if (!std::isfinite(x0)) fail("start position x0", x0, "m", "it must be finite");
  if (!std::isfinite(v0)) fail("start velocity v0", v0, "m/s", "it must be finite");
  if (!std::isfinite(xf)) fail("target position xf", xf, "m", "it must be finite");
  if (!std::isfinite(vf)) fail("target velocity vf", vf, "m/s", "it must be finite");
  if (!std::isfinite(a) || !(a > 0))
    fail("acceleration bound a (umax)", a, "m/s^2", "it must be finite and > 0");
}

void validate_transfer_inputs_per_axis(const Eigen::Vector2d& p0, const Eigen::Vector2d& v0,
                                       const Eigen::Vector2d& pf, const Eigen::Vector2d& vf,
                                       const Eigen::Vector2d& a) {
  for (int i = 0; i < 2; ++i) {
    try {
      validate_transfer_inputs(p0[i], v0[i], pf[i], vf[i], a[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(i == 0 ? "x axis: " : "y axis: ") + e.what());
    }
  }
}

}  // namespace mast::solvers
