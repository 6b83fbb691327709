// The automated tuning procedure of Fig. 3.4 on the Crazyflie model: from a k_theta 50 % too
// small and 100 % too large it finds gains that reach the target with one switch from every start
// of rings A and B, and the one-switch interval it reports overlaps the NLP estimate's 2-sigma
// interval from a motion-capture log of the identification manoeuvre (docs/quadrotor.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mast/fitting/k_theta/fit_k_theta.hpp"
#include "mast/fitting/k_theta/simulated_flight_log.hpp"
#include "mast/problems/quadrotor/k_theta_tuning.hpp"

namespace mp = mast::problems;
namespace mf = mast::fitting;

TEST(KThetaTuning, FromWrongGainsToOneSwitchEverywhereAndAgreesWithTheNlp) {
  const auto cf = mast::dynamics::crazyflie_2_0();
  const double beta = 7 * M_PI / 180;
  const double k_true = cf.gravity * std::tan(beta) / beta;
  // The NLP estimate from one motion-capture log, per axis.
  mf::SimulatedLogSpec log_spec = mf::identification_manoeuvre(mf::Sensing::motion_capture);
  log_spec.seed = 3;
  const auto log = mf::simulate_flight_log(log_spec);
  const mf::KThetaEstimate nlp[2] = {mf::fit_k_theta(log.x), mf::fit_k_theta(log.y)};
  for (double factor : {0.5, 2.0}) {
    mp::KThetaTuningSpec spec;
    spec.vehicle = cf;
    spec.angle_limit = beta;
    spec.initial_k_theta = {factor * k_true, factor * k_true};
    const auto r = mp::tune_k_theta(spec);
    EXPECT_TRUE(r.all_one_switch) << "start factor " << factor;
    for (const auto& p : r.verification)
      EXPECT_TRUE(p.reached && p.switches[0] <= 1 && p.switches[1] <= 1)
          << p.name << " switches " << p.switches[0] << "/" << p.switches[1];
    for (int a = 0; a < 2; ++a) {
      std::printf("[ tuning from %.1f x ] axis %d: k = %.3f, one switch in [%.3f, %.3f], %d trials; "
                  "NLP %.3f +- %.3f\n", factor, a, r.k_theta[a], r.one_switch_low[a],
                  r.one_switch_high[a], r.trials[a], nlp[a].k_theta, 2 * nlp[a].k_theta_stderr);
      EXPECT_LE(r.one_switch_low[a], nlp[a].k_theta + 2 * nlp[a].k_theta_stderr) << "axis " << a;
      EXPECT_GE(r.one_switch_high[a], nlp[a].k_theta - 2 * nlp[a].k_theta_stderr) << "axis " << a;
    }
  }
}
