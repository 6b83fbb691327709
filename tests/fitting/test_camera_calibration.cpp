// Camera-to-road calibration (thesis 8.3.1-8.3.2): least-squares polynomials,
// the divider interpolation on a synthetic road of known geometry, the effect of marker noise,
// camera-shake propagation (linearised against Monte Carlo), and the input checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mast/fitting/camera/camera_calibration.hpp"
#include "mast/fitting/camera/synthetic_road.hpp"

namespace mf = mast::fitting;

namespace {

// Message of the std::invalid_argument thrown by f (fails the test if none is thrown).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return {};
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

struct Errors {
  double max_x = 0, max_y = 0, max_norm = 0;  // m, against the truth
  double max_fit = 0;  // m, fitted map against the map with exact curves (fitting error only)
};

// Vehicles on a grid over the road: x = x0 .. 12 - x0 m (step 1 m), y = 5 .. 225 m (step 5 m).
Errors measure(const mf::SyntheticRoad& road, const mf::CalibrationResult& cal, double x0 = 0.5) {
  Errors e;
  for (double y = 5; y <= 225; y += 5)
    for (double x = x0; x <= 12 - x0 + 1e-9; x += 1) {
      const Eigen::Vector2d c = road.camera_pixel(x, y);
      const Eigen::Vector2d got = cal.to_road(c[0], c[1]);
      e.max_x = std::max(e.max_x, std::abs(got[0] - x));
      e.max_y = std::max(e.max_y, std::abs(got[1] - y));
      e.max_norm = std::max(e.max_norm, (got - Eigen::Vector2d(x, y)).norm());
      e.max_fit = std::max(e.max_fit, (got - mf::exact_curve_to_road(road, c[0], c[1])).norm());
    }
  return e;
}

mf::CalibrationResult calibrate(const mf::SyntheticRoad& road, int degree) {
  mf::CalibrationSpec spec = road.calibration;
  spec.degree = degree;
  spec.divider_degree = degree;
  return mf::calibrate_camera(road.d1, road.d2, spec);
}

}  // namespace

TEST(PolynomialFit, RecoversAKnownPolynomialExactly) {
  // p(u) = 3 - 2u + 0.5u^2 - 0.03u^3 on u in [0, 10], and the same shape on pixel abscissae.
  const std::vector<double> c = {3, -2, 0.5, -0.03};
  std::vector<double> u, v;
  for (int i = 0; i <= 12; ++i) {
    u.push_back(10.0 * i / 12.0 + 0.1 * (i % 3));
    v.push_back(c[0] + u.back() * (c[1] + u.back() * (c[2] + u.back() * c[3])));
  }
  const mf::Polynomial p = mf::fit_polynomial(u, v, 3, "test");
  ASSERT_EQ(p.degree(), 3);
  const Eigen::VectorXd pc = p.power_coefficients();
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(pc[k], c[k], 1e-9) << "coefficient " << k;
  for (double x = -1; x <= 11; x += 0.25) {
    const double truth = c[0] + x * (c[1] + x * (c[2] + x * c[3]));
    EXPECT_NEAR(p(x), truth, 1e-9 * std::max(1.0, std::abs(truth))) << "u = " << x;
    const double slope = c[1] + x * (2 * c[2] + x * 3 * c[3]);
    EXPECT_NEAR(p.derivative(x), slope, 1e-9 * std::max(1.0, std::abs(slope)));
  }
  // Pixel-sized abscissae (300 .. 1700 px): the centred, scaled basis keeps it exact.
  std::vector<double> up, vp;
  for (int i = 0; i <= 20; ++i) {
    const double x = 300 + 70.0 * i;
    up.push_back(x);
    const double t = (x - 1000) / 700;
    vp.push_back(500 + 80 * t - 30 * t * t + 12 * t * t * t - 4 * t * t * t * t);
  }
  const mf::Polynomial q = mf::fit_polynomial(up, vp, 4, "pixels");
  for (double x = 300; x <= 1700; x += 13) {
    const double t = (x - 1000) / 700;
    EXPECT_NEAR(q(x), 500 + 80 * t - 30 * t * t + 12 * t * t * t - 4 * t * t * t * t, 1e-9);
  }
  EXPECT_NEAR(mf::polynomial_rms(q, up, vp), 0.0, 1e-10);
}

TEST(PolynomialFit, IsLeastSquaresResidualOrthogonalToThePolynomials) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 3.0);
  std::vector<double> u, v;
  for (int i = 0; i < 40; ++i) {
    u.push_back(250 + 37.0 * i);
    v.push_back(600 - 0.1 * u.back() + 2e-5 * u.back() * u.back() + noise(rng));
  }
  for (int degree = 0; degree <= 5; ++degree) {
    const mf::Polynomial p = mf::fit_polynomial(u, v, degree, "orthogonality");
    // Normal equations: sum r_i s_i^k = 0 for k <= degree, in the test's own basis
    // s = (u - 1000) / 800 (any basis of the same space will do).
    for (int k = 0; k <= degree; ++k) {
      double dot = 0, norm_r = 0, norm_b = 0;
      for (std::size_t i = 0; i < u.size(); ++i) {
        const double r = v[i] - p(u[i]);
        const double b = std::pow((u[i] - 1000) / 800, k);
        dot += r * b;
        norm_r += r * r;
        norm_b += b * b;
      }
      EXPECT_LT(std::abs(dot), 1e-10 * std::sqrt(norm_r * norm_b) + 1e-9)
          << "degree " << degree << ", basis power " << k;
    }
    // And a perturbation of any coefficient increases the sum of squares.
    const double base = mf::polynomial_rms(p, u, v);
    for (int k = 0; k <= degree; ++k) {
      Eigen::VectorXd c = p.coefficients();
      c[k] += 1e-3;
      EXPECT_GT(mf::polynomial_rms(mf::Polynomial(p.centre(), p.scale(), c), u, v), base);
    }
  }
}

TEST(PolynomialFit, RejectsTooFewPointsAndNonFiniteValues) {
  const std::vector<double> u = {1, 2, 3}, v = {1, 4, 9};
  std::string m = error_of([&] { mf::fit_polynomial(u, v, 3, "divider D_1"); });
  EXPECT_TRUE(contains(m, "divider D_1")) << m;
  EXPECT_TRUE(contains(m, "3 markers")) << m;
  EXPECT_TRUE(contains(m, "degree-3")) << m;
  m = error_of([&] {
    mf::fit_polynomial({1, 2, std::numeric_limits<double>::quiet_NaN(), 4}, {1, 2, 3, 4}, 1, "D_2");
  });
  EXPECT_TRUE(contains(m, "D_2") && contains(m, "marker 2") && contains(m, "non-finite")) << m;
  m = error_of([&] { mf::fit_polynomial({1, 1, 1, 2}, {1, 2, 3, 4}, 2, "D_1"); });
  EXPECT_TRUE(contains(m, "2 distinct")) << m;
  m = error_of([&] { mf::fit_polynomial({1, 2}, {1}, 0, "D_1"); });
  EXPECT_TRUE(contains(m, "D_1")) << m;
}

TEST(CameraCalibration, InterpolationAndMetreConversionAreTheThesisFormulas) {
  mf::LocalLevelFrame f;  // d_1^L = 40, d_2^L = 60
  // u^L = (d_2 p_1 + d_1 p_2) / (d_1 + d_2), v^L = d_1^L + d_1 / (d_1 + d_2) d_2^L.
  Eigen::Vector2d l = mf::interpolate_local<double>(1.0, 3.0, 100.0, 200.0, f);
  EXPECT_DOUBLE_EQ(l[0], (3 * 100.0 + 1 * 200.0) / 4);
  EXPECT_DOUBLE_EQ(l[1], 40 + 0.25 * 60);
  l = mf::interpolate_local<double>(0.0, 5.0, 100.0, 200.0, f);  // on D_1
  EXPECT_DOUBLE_EQ(l[0], 100);
  EXPECT_DOUBLE_EQ(l[1], 40);
  l = mf::interpolate_local<double>(5.0, 0.0, 100.0, 200.0, f);  // on D_2
  EXPECT_DOUBLE_EQ(l[0], 200);
  EXPECT_DOUBLE_EQ(l[1], 100);
  // x = (d_off - v^L) w_act / w_img from D_2 (default), (v^L - d_off) ... from D_1;
  // y = (l_img - u^L) l_act / l_img (default, the thesis form) or (u^L - o) l_act / l_img.
  mf::MetreConversion m;  // 12 m / 60 px, 230 m / 1150 px, origin 1150, reversed, left edge D_2
  Eigen::Vector2d xy = mf::local_to_road<double>(150.0, 55.0, f, m);
  EXPECT_DOUBLE_EQ(xy[0], (100 - 55) * 0.2);
  EXPECT_DOUBLE_EQ(xy[1], (1150 - 150) * 0.2);
  m.left_edge = mf::Divider::d1;
  m.along_reversed = false;
  m.along_origin_px = 0;
  xy = mf::local_to_road<double>(150.0, 55.0, f, m);
  EXPECT_DOUBLE_EQ(xy[0], (55 - 40) * 0.2);
  EXPECT_DOUBLE_EQ(xy[1], 150 * 0.2);
}

TEST(SyntheticRoad, MarkersAreInTheImageAndTheSatelliteFrameIsLinear) {
  const mf::SyntheticRoad road = mf::make_synthetic_road({});
  ASSERT_EQ(road.d1.u_c.size(), 24u);  // lamp posts every 10 m over 230 m
  ASSERT_EQ(road.d2.u_c.size(), 24u);
  for (const auto* d : {&road.d1, &road.d2})
    for (std::size_t i = 0; i < d->u_c.size(); ++i) {
      EXPECT_GT(d->u_c[i], 0);
      EXPECT_LT(d->u_c[i], 1920);
      EXPECT_GT(d->v_c[i], 0);
      EXPECT_LT(d->v_c[i], 1080);
    }
  // {L}: 0.2 m/px, D_1 at v^L = 40, D_2 at 100; the metre conversion inverts it exactly.
  const Eigen::Vector2d a = road.local_pixel(12, 0), b = road.local_pixel(0, 230);
  EXPECT_DOUBLE_EQ(a[1], 40);
  EXPECT_DOUBLE_EQ(b[1], 100);
  EXPECT_DOUBLE_EQ(a[0] - b[0], 1150);
  const Eigen::Vector2d l = road.local_pixel(3.7, 81.2);
  const Eigen::Vector2d xy =
      mf::local_to_road<double>(l[0], l[1], road.calibration.local, road.calibration.metres);
  EXPECT_NEAR(xy[0], 3.7, 1e-12);
  EXPECT_NEAR(xy[1], 81.2, 1e-12);
}

TEST(CameraCalibration, OrthographicCameraIsExactWithStraightLines) {
  mf::SyntheticRoadSpec spec;
  spec.camera.kind = mf::RoadCamera::Kind::orthographic;
  const mf::SyntheticRoad road = mf::make_synthetic_road(spec);
  const mf::CalibrationResult cal = calibrate(road, 1);
  EXPECT_LT(cal.rms_p1_px, 1e-9);
  EXPECT_LT(cal.rms_q2_px, 1e-9);
  const Errors e = measure(road, cal);
  EXPECT_LT(e.max_norm, 1e-9);
}

TEST(CameraCalibration, RecoversKnownRoadPositionsAndImprovesWithDegree) {
  const mf::SyntheticRoad road = mf::make_synthetic_road({});
  // The floor: the thesis's interpolation with exact divider curves and exact along-maps. It
  // is not zero on a perspective camera (the fraction d_1^C / (d_1^C + d_2^C) along v^C is not
  // the fraction across the road), and no polynomial degree removes it.
  double floor_x = 0, floor_y = 0;
  for (double y = 5; y <= 225; y += 5)
    for (double x = 0.5; x <= 11.5; x += 1) {
      const Eigen::Vector2d c = road.camera_pixel(x, y);
      const Eigen::Vector2d e = mf::exact_curve_to_road(road, c[0], c[1]);
      floor_x = std::max(floor_x, std::abs(e[0] - x));
      floor_y = std::max(floor_y, std::abs(e[1] - y));
    }
  std::printf("floor (exact curves): max |dx| %.4f m, max |dy| %.4f m\n", floor_x, floor_y);
  EXPECT_LT(floor_x, 0.15);
  EXPECT_LT(floor_y, 0.10);

  std::vector<Errors> by_degree;
  for (int degree = 1; degree <= 5; ++degree) {
    const mf::CalibrationResult cal = calibrate(road, degree);
    const Errors e = measure(road, cal);
    std::printf(
        "degree %d: marker RMS p_1 %.4f p_2 %.4f px (L); max |dx| %.4f |dy| %.4f |d| %.4f m; "
        "fit error %.4f m\n",
        degree, cal.rms_p1_px, cal.rms_p2_px, e.max_x, e.max_y, e.max_norm, e.max_fit);
    by_degree.push_back(e);
  }
  // The fitting error (against the exact-curve map) shrinks steadily with the degree.
  for (std::size_t k = 1; k < by_degree.size(); ++k)
    EXPECT_LT(by_degree[k].max_fit, 0.5 * by_degree[k - 1].max_fit) << "degree " << k + 1;
  // Along the road the error falls to the floor; across it is the floor from degree 2 on.
  EXPECT_GT(by_degree[0].max_y, 2.0);           // degree 1: metres (perspective along the road)
  EXPECT_LT(by_degree[1].max_y, 0.6);           // degree 2
  EXPECT_LT(by_degree[2].max_y, floor_y + 0.03);  // degree 3
  EXPECT_LT(by_degree[2].max_norm, 0.2);
  EXPECT_LT(by_degree[2].max_fit, 0.03);
  EXPECT_LT(by_degree[4].max_fit, 0.002);
  EXPECT_LT(by_degree[4].max_norm, std::hypot(floor_x, floor_y) + 0.002);
}

TEST(CameraCalibration, MarkerNoiseIncreasesTheError) {
  mf::SyntheticRoadSpec spec;
  const mf::SyntheticRoad exact = mf::make_synthetic_road(spec);
  const Errors clean = measure(exact, calibrate(exact, 3), 1.5);
  std::printf("marker noise 0.0 px: max fit error %.4f m, max error %.4f m\n", clean.max_fit,
              clean.max_norm);
  double previous = clean.max_fit, previous_norm = clean.max_norm;
  for (double noise : {0.5, 2.0}) {
    double mean_fit = 0, mean_norm = 0;
    const int seeds = 5;
    for (int s = 1; s <= seeds; ++s) {
      spec.marker_noise_px = noise;
      spec.seed = static_cast<std::uint64_t>(s);
      const mf::SyntheticRoad road = mf::make_synthetic_road(spec);
      // Vehicles at least 1.5 m (about 6 px in v^C) inside the dividers, so that a noisy
      // divider curve does not put them outside.
      const Errors e = measure(road, calibrate(road, 3), 1.5);
      mean_fit += e.max_fit / seeds;
      mean_norm += e.max_norm / seeds;
    }
    std::printf(
        "marker noise %.1f px: mean over 5 seeds of max fit error %.4f m, of max error %.4f m\n",
        noise, mean_fit, mean_norm);
    EXPECT_GT(mean_fit, 1.5 * previous) << "noise " << noise;
    EXPECT_GT(mean_norm, previous_norm) << "noise " << noise;
    previous = mean_fit;
    previous_norm = mean_norm;
  }
}

TEST(CameraShake, OrthographicCameraGivesTheThesisNumbers) {
  mf::SyntheticRoadSpec spec;
  spec.camera.kind = mf::RoadCamera::Kind::orthographic;  // 0.2 m per camera pixel
  const mf::SyntheticRoad road = mf::make_synthetic_road(spec);
  const mf::CalibrationResult cal = calibrate(road, 1);
  const Eigen::Vector2d c = road.camera_pixel(6, 115);
  const mf::ShakeSpread s = mf::propagate_shake(cal, c[0], c[1]);  // 10 px u, 12 px v
  // u is along the road (y), v across it (x): 10 px -> 2.0 m in y, 12 px -> 2.4 m in x.
  EXPECT_NEAR(s.sigma_y_linear, 2.0, 1e-9);
  EXPECT_NEAR(s.sigma_x_linear, 2.4, 1e-9);
  EXPECT_NEAR(std::abs(s.jacobian(1, 0)), 0.2, 1e-12);
  EXPECT_NEAR(std::abs(s.jacobian(0, 1)), 0.2, 1e-12);
  EXPECT_NEAR(s.sigma_y_mc, 2.0, 0.05 * 2.0);
  EXPECT_NEAR(s.sigma_x_mc, 2.4, 0.05 * 2.4);
}

TEST(CameraShake, MonteCarloAgreesWithLinearisationOnThePerspectiveCamera) {
  const mf::SyntheticRoad road = mf::make_synthetic_road({});
  const mf::CalibrationResult cal = calibrate(road, 3);
  for (const auto& [x, y] : {std::pair{6.0, 115.0}, std::pair{2.0, 20.0}, std::pair{10.0, 210.0}}) {
    const Eigen::Vector2d c = road.camera_pixel(x, y);
    const mf::ShakeSpread s = mf::propagate_shake(cal, c[0], c[1]);
    std::printf("shake at (%.0f, %.0f) m: linear sx %.3f sy %.3f, Monte Carlo sx %.3f sy %.3f m\n",
                x, y, s.sigma_x_linear, s.sigma_y_linear, s.sigma_x_mc, s.sigma_y_mc);
    EXPECT_NEAR(s.sigma_x_mc, s.sigma_x_linear, 0.05 * s.sigma_x_linear) << x << ", " << y;
    EXPECT_NEAR(s.sigma_y_mc, s.sigma_y_linear, 0.05 * s.sigma_y_linear) << x << ", " << y;
    // AutoDiff Jacobian against central differences of the map itself.
    const double h = 1e-3;
    const Eigen::Vector2d du =
        (cal.to_road(c[0] + h, c[1]) - cal.to_road(c[0] - h, c[1])) / (2 * h);
    const Eigen::Vector2d dv =
        (cal.to_road(c[0], c[1] + h) - cal.to_road(c[0], c[1] - h)) / (2 * h);
    EXPECT_NEAR((s.jacobian.col(0) - du).norm(), 0.0, 1e-7);
    EXPECT_NEAR((s.jacobian.col(1) - dv).norm(), 0.0, 1e-7);
  }
  // Deterministic: the same seed gives the same numbers.
  const Eigen::Vector2d c = road.camera_pixel(6, 115);
  EXPECT_EQ(mf::propagate_shake(cal, c[0], c[1]).sigma_x_mc,
            mf::propagate_shake(cal, c[0], c[1]).sigma_x_mc);
}

TEST(CameraCalibration, BadInputNamesTheDividerAndQuantity) {
  const mf::SyntheticRoad road = mf::make_synthetic_road({});
  mf::CalibrationSpec spec = road.calibration;

  mf::DividerMarkers few = road.d2;
  few.u_c.resize(3);
  few.v_c.resize(3);
  few.u_l.resize(3);
  std::string m = error_of([&] { mf::calibrate_camera(road.d1, few, spec); });
  EXPECT_TRUE(contains(m, "D_2") && contains(m, "3 markers") && contains(m, "degree-3")) << m;

  mf::DividerMarkers nan = road.d1;
  nan.v_c[5] = std::numeric_limits<double>::quiet_NaN();
  m = error_of([&] { mf::calibrate_camera(nan, road.d2, spec); });
  EXPECT_TRUE(contains(m, "D_1") && contains(m, "marker 5")) << m;

  mf::DividerMarkers short_l = road.d1;
  short_l.u_l.pop_back();
  m = error_of([&] { mf::calibrate_camera(short_l, road.d2, spec); });
  EXPECT_TRUE(contains(m, "D_1") && contains(m, "differ in size")) << m;

  mf::CalibrationSpec bad = spec;
  bad.local.d2_px = 0;
  m = error_of([&] { mf::calibrate_camera(road.d1, road.d2, bad); });
  EXPECT_TRUE(contains(m, "d_2^L")) << m;

  // Coinciding dividers: d_1^C + d_2^C = 0 everywhere.
  m = error_of([&] { mf::calibrate_camera(road.d1, road.d1, spec); });
  EXPECT_TRUE(contains(m, "coincide") && contains(m, "d_1^C + d_2^C")) << m;

  const mf::CalibrationResult cal = mf::calibrate_camera(road.d1, road.d2, spec);
  // A vehicle outside the dividers (2 m beyond the left edge D_2, and beyond D_1).
  Eigen::Vector2d c = road.camera_pixel(-2, 100);
  m = error_of([&] { cal.to_road(c[0], c[1]); });
  EXPECT_TRUE(contains(m, "beyond divider D_2") && contains(m, "d_2^C")) << m;
  c = road.camera_pixel(14, 100);
  m = error_of([&] { cal.to_road(c[0], c[1]); });
  EXPECT_TRUE(contains(m, "beyond divider D_1") && contains(m, "d_1^C")) << m;
  // On the divider itself is fine.
  c = road.camera_pixel(0, 100);
  EXPECT_NEAR(cal.to_road(c[0], c[1])[0], 0.0, 0.01);
  // Far beyond the markers along the road, and a NaN pixel.
  m = error_of([&] { cal.to_road(5000, 500); });
  EXPECT_TRUE(contains(m, "outside the markers of divider")) << m;
  m = error_of([&] { cal.to_road(std::numeric_limits<double>::quiet_NaN(), 500); });
  EXPECT_TRUE(contains(m, "not finite")) << m;

  // Dividers that cross in the image: d_1^C + d_2^C = 0 where they meet.
  mf::DividerMarkers a, b;
  for (int i = 0; i <= 10; ++i) {
    const double u = 100.0 * i;
    a.u_c.push_back(u);
    a.v_c.push_back(100);
    a.u_l.push_back(u);
    b.u_c.push_back(u);
    b.v_c.push_back(100 + 0.2 * (u - 200));
    b.u_l.push_back(u);
  }
  mf::CalibrationSpec lines = spec;
  lines.degree = lines.divider_degree = 1;
  const mf::CalibrationResult crossed = mf::calibrate_camera(a, b, lines);
  m = error_of([&] { crossed.to_road(200, 100); });
  EXPECT_TRUE(contains(m, "d_1^C + d_2^C") && contains(m, "meet or cross")) << m;

  // Shake spec checks.
  c = road.camera_pixel(6, 115);
  mf::ShakeSpec shake;
  shake.sigma_v_px = -1;
  m = error_of([&] { mf::propagate_shake(cal, c[0], c[1], shake); });
  EXPECT_TRUE(contains(m, "sigma_v_px")) << m;
}
