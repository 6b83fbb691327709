#pragma once
// Brent's method (zeroin, Brent 1973): inverse-quadratic / secant steps with bisection as the
// safeguard, so it converges superlinearly on smooth g and never worse than bisection on kinks.
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace mast::dynamics {

/// A root of f in [a, b], given fa = f(a) and fb = f(b) of opposite signs (or one of them zero).
/// The bracket shrinks to width about 2 * (2 eps |root| + xtol / 2); at most max_iter calls of f.
template <class F>
double brent_root(F&& f, double a, double b, double fa, double fb, double xtol,
                  int max_iter = 200) {
  if (fa == 0) return a;
  if (fb == 0) return b;
  if ((fa > 0) == (fb > 0) || !std::isfinite(fa) || !std::isfinite(fb)) {
    std::ostringstream msg;
    msg << "brent_root: f(a) = " << fa << " and f(b) = " << fb << " at a = " << a << ", b = " << b
        << " must be finite with opposite signs";
    throw std::invalid_argument(msg.str());
  }
  constexpr double eps = std::numeric_limits<double>::epsilon();
  double c = a, fc = fa, d = b - a, e = d;
  for (int iter = 0; iter < max_iter; ++iter) {
    if ((fb > 0) == (fc > 0)) {  // keep the root between b and c
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {  // b is the best estimate so far
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2 * eps * std::abs(b) + 0.5 * xtol;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0) return b;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      double p, q;
      const double s = fb / fa;
      if (a == c) {  // secant
        p = 2 * m * s;
        q = 1 - s;
      } else {  // inverse quadratic interpolation
        const double qa = fa / fc, r = fb / fc;
        p = s * (2 * m * qa * (qa - r) - (b - a) * (r - 1));
        q = (qa - 1) * (r - 1) * (s - 1);
      }
      if (p > 0) q = -q;
      p = std::abs(p);
      if (2 * p < 3 * m * q - std::abs(tol * q) && p < std::abs(0.5 * e * q)) {
        e = d;
        d = p / q;
      } else {
        d = e = m;
      }
    } else {
      d = e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0 ? tol : -tol);
    fb = f(b);
  }
  return b;  // max_iter reached: the best estimate, still inside the bracket
}

}  // namespace mast::dynamics
