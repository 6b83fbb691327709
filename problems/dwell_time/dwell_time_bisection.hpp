#pragma once
// The bisection on T shared by every upper bound that tests one dwell time at a time (the LMI by
// interior point or by its penalty, the polynomial functions). Certification is monotone in T in
// exact arithmetic (a certificate at T holds at every T' > T), numerically only up to the
// solvers' tolerances, so the bisection keeps the invariant "hi is certified" and returns hi:
// whatever happens near the threshold, the reported T carries a certificate that was checked.
#include <algorithm>
#include <chrono>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace mast::problems {

struct DwellTimeBisection {
  std::string what;                  // "Geromel-Colaneri", for messages
  double upper_bound = 0;            // s, the first T tried; doubled while not certified
  double lower_bound = 0;            // s, an end known not to be certifiable (0, or a witness)
  int max_doublings = 30;
  double relative_tolerance = 1e-6;  // stops at (hi - lo) <= tolerance * hi
  int max_bisections = 200;
  double time_limit_s = 0;           // 0: none; the doublings end with an error, the bisection with cut_short
};

/// The bisection settings of a bound's options struct: its upper_bound (default_upper where it
/// is 0), max_doublings, relative_tolerance, time_limit_s, and lower_bound and max_bisections
/// where the struct has them.
template <class Options>
DwellTimeBisection bisection_settings(const Options& o, std::string what, double default_upper) {
  DwellTimeBisection b;
  b.what = std::move(what);
  b.upper_bound = o.upper_bound > 0 ? o.upper_bound : default_upper;
  if constexpr (requires { o.lower_bound; }) b.lower_bound = o.lower_bound;
  b.max_doublings = o.max_doublings;
  b.relative_tolerance = o.relative_tolerance;
  if constexpr (requires { o.max_bisections; }) b.max_bisections = o.max_bisections;
  b.time_limit_s = o.time_limit_s;
  return b;
}

template <class Test>
struct DwellTimeBisectionResult {
  double certified = 0;          // s, hi
  double uncertified_below = 0;  // s, lo
  Test at;                       // the test at hi
  bool cut_short = false;
};

/// The describe of a Test that carries the solver's `message` and the LMI's `margin`.
template <class Test>
std::string message_and_margin(const Test& t) {
  std::ostringstream m;
  m << t.message << ", margin " << t.margin;
  return m.str();
}

/// test(T) returns a Test with a bool `certified`; describe(Test) says why the last failed, for
/// the message of the std::runtime_error thrown when no doubling of the upper bound certifies.
template <class Test>
DwellTimeBisectionResult<Test> bisect_dwell_time(const DwellTimeBisection& o, const std::function<Test(double)>& test,
                                                 const std::function<std::string(const Test&)>& describe) {
  const auto start = std::chrono::steady_clock::now();
  const auto out_of_time = [&] {
    return o.time_limit_s > 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > o.time_limit_s;
  };
  double hi = o.upper_bound, lo = std::min(o.lower_bound, o.upper_bound);
  Test at_hi = test(hi);
  for (int k = 0; !at_hi.certified; ++k) {
    if (k == o.max_doublings || out_of_time()) {
      std::ostringstream m;
      m << o.what << ": no certificate up to T = " << hi << " s after " << k << " doublings of the upper bound"
        << (out_of_time() ? " (time limit reached)" : "") << " (last: " << describe(at_hi) << ")";
      throw std::runtime_error(m.str());
    }
    lo = hi;
    hi *= 2;
    at_hi = test(hi);
  }
  DwellTimeBisectionResult<Test> out;
  for (int k = 0; k < o.max_bisections && hi - lo > o.relative_tolerance * hi; ++k) {
    if (out_of_time()) {
      out.cut_short = true;
      break;
    }
    const double mid = 0.5 * (lo + hi);
    Test r = test(mid);
    if (r.certified) {
      hi = mid;
      at_hi = std::move(r);
    } else {
      lo = mid;
    }
  }
  out.certified = hi;
  out.uncertified_below = lo;
  out.at = std::move(at_hi);
  return out;
}

}  // namespace mast::problems
