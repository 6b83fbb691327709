// Validation, the existence check (5.8) and the worst-case capture time of min_max_pursuit.hpp.
#include "mast/solvers/closed_form/min_max_pursuit.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mast::solvers {

namespace {

std::string link_name(const PursuitLink& link) {
  std::ostringstream s;
  s << "pursuit link follower " << link.follower_id << " -> parent " << link.parent_id;
  return s.str();
}

[[noreturn]] void fail(const PursuitLink& link, const std::string& what) {
  throw std::invalid_argument(link_name(link) + ": " + what);
}

void validate_state(const PursuitLink& link, double z, double zdot) {
  if (!std::isfinite(z)) {
    std::ostringstream m;
    m << "difference position z = " << z << " m is invalid; it must be finite";
    fail(link, m.str());
  }
  if (!std::isfinite(zdot)) {
    std::ostringstream m;
    m << "difference velocity zdot = " << zdot << " m/s is invalid; it must be finite";
    fail(link, m.str());
  }
}

}  // namespace

void validate_pursuit_link(const PursuitLink& link) {
  const double bi = link.accel_bound_follower, bp = link.accel_bound_parent;
  if (!std::isfinite(bi) || !(bi > 0)) {
    std::ostringstream m;
    m << "follower acceleration bound beta_i = " << bi
      << " m/s^2 is invalid; it must be finite and > 0";
    fail(link, m.str());
  }
  if (!std::isfinite(bp) || !(bp > 0)) {
    std::ostringstream m;
    m << "parent acceleration bound beta_p = " << bp
      << " m/s^2 is invalid; it must be finite and > 0";
    fail(link, m.str());
  }
  if (!(bi > bp)) {
    std::ostringstream m;
    m << "follower acceleration bound beta_i = " << bi
      << " m/s^2 must exceed the parent's beta_p = " << bp
      << " m/s^2 (the follower could never catch a parent that runs away at full input)";
    fail(link, m.str());
  }
}

const char* to_string(PursuitExistence status) {
  switch (status) {
    case PursuitExistence::holds: return "holds";
    case PursuitExistence::outside_range: return "outside_range";
    case PursuitExistence::bound_too_small: return "bound_too_small";
  }
  return "unknown";
}

PursuitExistenceCheck check_pursuit_existence(const PursuitLink& link, double z0, double zdot0,
                                              double r) {
  validate_pursuit_link(link);
  validate_state(link, z0, zdot0);
  if (!std::isfinite(r) || !(r > 0)) {
    std::ostringstream m;
    m << "communication radius r = " << r << " m is invalid; it must be finite and > 0";
    fail(link, m.str());
  }
  PursuitExistenceCheck c;
  c.follower_id = link.follower_id;
  c.parent_id = link.parent_id;
  c.range_margin = r - std::abs(z0);
  std::ostringstream m;
  m << link_name(link) << ": (5.8) ";
  if (!(c.range_margin > 0)) {
    c.status = PursuitExistence::outside_range;
    c.min_accel_bound_follower = std::numeric_limits<double>::infinity();
    m << "fails: |z(0)| = " << std::abs(z0) << " m is not < the communication radius r = " << r
      << " m (r - |z(0)| > 0 is required); no follower bound satisfies it";
  } else {
    c.min_accel_bound_follower =
        link.accel_bound_parent + zdot0 * zdot0 / (2 * c.range_margin);
    if (link.accel_bound_follower > c.min_accel_bound_follower) {
      c.status = PursuitExistence::holds;
      m << "holds: beta_i = " << link.accel_bound_follower << " m/s^2 > "
        << c.min_accel_bound_follower << " m/s^2";
    } else {
      c.status = PursuitExistence::bound_too_small;
      m << "fails: beta_i = " << link.accel_bound_follower
        << " m/s^2 must be strictly greater than beta_p + zdot(0)^2 / (2 (r - |z(0)|)) = "
        << c.min_accel_bound_follower << " m/s^2 (beta_p = " << link.accel_bound_parent
        << " m/s^2, zdot(0) = " << zdot0 << " m/s, r - |z(0)| = " << c.range_margin << " m)";
    }
  }
  c.message = m.str();
  return c;
}

TransferProfile worst_case_capture(const PursuitLink& link, double z, double zdot) {
  validate_pursuit_link(link);
  validate_state(link, z, zdot);
  return time_optimal_transfer(z, zdot, 0, 0, link.relative_accel_bound());
}

}  // namespace mast::solvers
