// Identification of one thesis-sized case: six vehicles (one replayed), 15 s at
// 10 Hz, case S3's scene with the thesis's camera noise, five gains free. Ceres's
// Levenberg-Marquardt and Ipopt (Gauss-Newton Hessian) on exact derivatives against
// derivative-free BOBYQA on the same problem, with and without fitted initial states; one
// simulation of the case is the baseline. Counters: evaluations = residual evaluations per fit
// (simulations; those with the Jacobian are counted in jacobians).
#include <benchmark/benchmark.h>

#include <cmath>

#include "mast/fitting/traffic/fit_lane_less.hpp"
#include "mast/fitting/traffic/synthetic_traffic.hpp"
#include "tests/support/s3_scene.hpp"

namespace {

namespace tr = mast::dynamics::traffic;
using mast::problems::TrafficParameter;

const mast::fitting::SyntheticCase& thesis_case() {
  static const mast::fitting::SyntheticCase c = [] {
    tr::LaneLessOptions o = mast::testing::s3_options();
    o.gains.vx_smoothing = 0.05;
    return mast::fitting::synthetic_case(mast::testing::s3_scene(), {}, o, {}, "S3");
  }();
  return c;
}

mast::problems::IdentificationSetup setup(bool initial_states) {
  mast::problems::IdentificationSetup s;
  s.free = {TrafficParameter::k_y, TrafficParameter::b_y, TrafficParameter::g_y, TrafficParameter::k_x,
            TrafficParameter::b_x};
  s.fixed.gains.k_y = 0.5, s.fixed.gains.b_y = 1.5, s.fixed.gains.g_y = 6.25, s.fixed.gains.k_tilde = 0.3;
  s.fixed.gains.k_x = 0.75, s.fixed.gains.b_x = 1.75, s.fixed.gains.m = 0.2, s.fixed.gains.v_y0 = 14;
  s.fixed.gains.vx_smoothing = 0.05;
  s.fit_initial_state = initial_states;
  return s;
}

void fit(benchmark::State& state, const char* solver, bool initial_states) {
  const auto& c = thesis_case();
  const auto s = setup(initial_states);
  mast::fitting::LaneLessFitOptions o;
  o.solver = solver;
  int evaluations = 0, jacobians = 0, iterations = 0;
  for (auto _ : state) {
    const auto e = mast::fitting::fit_lane_less({c.c}, s, o);
    if (!e.success()) state.SkipWithError("fit failed");
    evaluations = e.evaluations;
    jacobians = e.solve.jacobian_evaluations;
    iterations = e.solve.iterations;
    benchmark::DoNotOptimize(e.estimate.data());
  }
  state.counters["evaluations"] = evaluations;
  state.counters["jacobians"] = jacobians;
  state.counters["iterations"] = iterations;
}

void BM_SimulateThesisCase(benchmark::State& state) {
  const auto& c = thesis_case();
  const auto x0 = mast::problems::observed_initial_state(c.c);
  tr::LaneLessGains<double> g;
  for (auto _ : state) {
    auto sim = mast::problems::simulate_identification_case<double>(c.c, g, 1.0, x0);
    benchmark::DoNotOptimize(sim.x.data());
  }
}
BENCHMARK(BM_SimulateThesisCase)->Unit(benchmark::kMicrosecond);

// One forward-mode pass (residuals and their exact Jacobian) for the five gains: what each
// Ipopt iteration pays on top of its objective evaluations.
void BM_JacobianThesisCase(benchmark::State& state) {
  const auto& c = thesis_case();
  const auto s = setup(false);
  const Eigen::VectorXd theta = mast::problems::theta_start({c.c}, s);
  for (auto _ : state) {
    Eigen::VectorXd r;
    auto J = mast::problems::identification_jacobian({c.c}, s, theta, &r);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_JacobianThesisCase)->Unit(benchmark::kMicrosecond);

void BM_FitThesisCaseCeres(benchmark::State& s) { fit(s, "ceres", false); }
void BM_FitThesisCaseCeresInitialStates(benchmark::State& s) { fit(s, "ceres", true); }
BENCHMARK(BM_FitThesisCaseCeres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitThesisCaseCeresInitialStates)->Unit(benchmark::kMillisecond);
void BM_FitThesisCaseIpopt(benchmark::State& s) { fit(s, "ipopt", false); }
void BM_FitThesisCaseBobyqa(benchmark::State& s) { fit(s, "nlopt-bobyqa", false); }
void BM_FitThesisCaseIpoptInitialStates(benchmark::State& s) { fit(s, "ipopt", true); }
void BM_FitThesisCaseBobyqaInitialStates(benchmark::State& s) { fit(s, "nlopt-bobyqa", true); }
BENCHMARK(BM_FitThesisCaseIpopt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitThesisCaseBobyqa)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitThesisCaseIpoptInitialStates)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitThesisCaseBobyqaInitialStates)->Unit(benchmark::kMillisecond);

}  // namespace
