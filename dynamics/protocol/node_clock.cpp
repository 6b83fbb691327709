#include "mast/dynamics/protocol/node_clock.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include "mast/common/assert.hpp"

namespace mast::dynamics::protocol {

double LocalClock::timestamp(double t) { return read(t) + p_.jitter * unit_(rng_); }

double LocalClock::true_time(double local) const {
  const double rate = 1 + p_.drift_ppm * 1e-6;
  const double t = (local - p_.offset) / rate;
  if (p_.drift_change_ppm == 0 || t <= p_.drift_change_at) return t;
  // After the change the reading grows at rate + change: solve that linear piece.
  const double at = p_.drift_change_at;
  return at + (local - read(at)) / (rate + p_.drift_change_ppm * 1e-6);
}

void ReferenceSync::add(double own, double reference) {
  own_.push_back(own);
  ref_.push_back(reference);
  while (own_.size() > window_) {
    own_.pop_front();
    ref_.pop_front();
  }
  fit();
}

void ReferenceSync::fit() {
  const auto n = static_cast<double>(own_.size());
  double mo = 0, mr = 0;
  for (std::size_t k = 0; k < own_.size(); ++k) mo += own_[k], mr += ref_[k];
  mo /= n, mr /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < own_.size(); ++k) {
    sxx += (own_[k] - mo) * (own_[k] - mo);
    sxy += (own_[k] - mo) * (ref_[k] - mr);
  }
  // Fewer than two distinct times: the offset alone.
  b_ = sxx > 0 ? sxy / sxx : 1.0;
  a_ = mr - b_ * mo;
  mean_own_ = mo;
  sxx_ = sxx;
}

double ReferenceSync::to_reference(double own) const {
  MAST_ASSERT(ready(), "ReferenceSync: no synchronisation pair yet");
  return a_ + b_ * own;
}

double ReferenceSync::to_own(double reference) const {
  MAST_ASSERT(ready(), "ReferenceSync: no synchronisation pair yet");
  return (reference - a_) / b_;
}

double ReferenceSync::predicted_error(double own, double jitter) const {
  const auto n = static_cast<double>(own_.size());
  if (n == 0) return std::numeric_limits<double>::infinity();
  const double lever = sxx_ > 0 ? (own - mean_own_) * (own - mean_own_) / sxx_ : 0.0;
  return std::sqrt(2.0) * jitter * std::sqrt(1.0 / n + lever);
}

}  // namespace mast::dynamics::protocol
