#pragma once
// Local clocks of the protocol's nodes and reference-broadcast synchronisation (thesis 6.2.1:
// "Node 0 broadcasts a synchronization packet which is received by Node 1 at t_1 and Node 2 at
// t_2. Node 1 now sends its packet reception time ... repeated ten times. Node 2 uses these ten
// time-stamps to calculate its local clock offset ... and correct for any clock drift";
// re-synchronisation keeps "a sliding window average of the last ten" differences).
//
// A clock reads local(t) = t + offset + drift_ppm 1e-6 t for true time t; a reception
// timestamp adds independent Gaussian jitter (the radio's interrupt latency). RBS removes the
// sender's delay: both receivers timestamp the same broadcast.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <random>

namespace mast::dynamics::protocol {

struct ClockParameters {
  double offset = 0;     // s, local minus true at t = 0
  double drift_ppm = 0;  // parts per million (crystals: tens)
  double jitter = 0;     // s, standard deviation of a reception timestamp
  // A change of drift at a true time (a crystal warming up): the synchronisation only learns
  // it from later broadcasts.
  double drift_change_ppm = 0;
  double drift_change_at = 0;  // s
};

class LocalClock {
 public:
  explicit LocalClock(ClockParameters p = {}, std::uint64_t seed = 1) : p_(p), rng_(seed) {}
  /// The local reading at true time t, without jitter.
  double read(double t) const {
    const double extra = t > p_.drift_change_at ? p_.drift_change_ppm * 1e-6 * (t - p_.drift_change_at) : 0.0;
    return t + p_.offset + p_.drift_ppm * 1e-6 * t + extra;
  }
  /// The true time at which the clock reads `local` (inverse of read, which is increasing).
  double true_time(double local) const;
  /// A reception timestamp of an event at true time t: read(t) plus jitter.
  double timestamp(double t);
  const ClockParameters& parameters() const { return p_; }

 private:
  ClockParameters p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

/// A node's map from its own clock to the reference clock (node 1's), fitted by least squares
/// to the last `window` pairs (own timestamp, reference timestamp) of common broadcasts:
/// reference = a + b own. One pair gives the offset alone (b = 1).
class ReferenceSync {
 public:
  explicit ReferenceSync(std::size_t window = 10) : window_(window < 1 ? 1 : window) {}
  void add(double own, double reference);
  std::size_t pairs() const { return own_.size(); }
  bool ready() const { return !own_.empty(); }
  /// The reference time at this node's local time `own`; throws common::InternalError if no pair.
  double to_reference(double own) const;
  /// This node's local time at which the reference clock shows `reference`.
  double to_own(double reference) const;
  double rate() const { return b_; }  // reference seconds per own second
  /// Standard deviation of to_reference(own) for timestamps with the given jitter on both sides:
  /// the least-squares prediction sqrt(2) sigma sqrt(1/N + (own - mean)^2 / Sxx).
  double predicted_error(double own, double jitter) const;

 private:
  void fit();
  std::size_t window_;
  std::deque<double> own_, ref_;
  double a_ = 0, b_ = 1, mean_own_ = 0, sxx_ = 0;
};

}  // namespace mast::dynamics::protocol
