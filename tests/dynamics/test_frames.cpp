// Frames of thesis 3.1 and 4.2.4: WGS84, {E}, the equirectangular projection to {L} with
// errata 4 (docs/errata.md), and R_V^L of (3.1).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mast/dynamics/frames/equirectangular.hpp"
#include "mast/dynamics/frames/geodetic.hpp"
#include "mast/dynamics/frames/vehicle_frame.hpp"
#include "tests/support/property_cases.hpp"
#include "tests/support/error_of.hpp"

namespace md = mast::dynamics;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kA = 6378137.00;  // thesis 4.2.4
constexpr double kB = 6356752.31;

using mast::testing::error_of;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Longitude difference in degrees, wrapped (-180 and 180 are the same meridian).
double lon_diff_deg(double a, double b) { return md::rad_to_deg(std::abs(md::wrap_angle(a - b))); }

// Radii written in the a, b form, independent of the library's e^2 form.
double meridian_radius_ab(double lat) {
  const double c = std::cos(lat), s = std::sin(lat);
  return kA * kA * kB * kB / std::pow(kA * kA * c * c + kB * kB * s * s, 1.5);
}
double normal_radius_ab(double lat) {
  const double c = std::cos(lat), s = std::sin(lat);
  return kA * kA / std::sqrt(kA * kA * c * c + kB * kB * s * s);
}

// Great-circle distance on a sphere of radius r (haversine).
double haversine(double lat1, double lon1, double lat2, double lon2, double r) {
  const double h = std::pow(std::sin((lat2 - lat1) / 2), 2) +
                   std::cos(lat1) * std::cos(lat2) * std::pow(std::sin((lon2 - lon1) / 2), 2);
  return 2 * r * std::asin(std::sqrt(h));
}

}  // namespace

TEST(Wgs84, ConstantsAsTheThesisGivesThem) {
  EXPECT_EQ(md::Wgs84::equatorial_radius, 6378137.00);
  EXPECT_EQ(md::Wgs84::polar_radius, 6356752.31);
  EXPECT_NEAR(1.0 / md::Wgs84::flattening, 298.26, 0.005);  // the thesis's rounding
  const double f = md::Wgs84::flattening;
  EXPECT_NEAR(md::Wgs84::eccentricity_squared, 2 * f - f * f, 1e-16);
  // Published WGS84 e^2; the thesis rounds R_p (6356752.314245 m) to the centimetre, which moves
  // e^2 by 2 R_p dR_p / R_eq^2 = 1.3e-9.
  EXPECT_NEAR(md::Wgs84::eccentricity_squared, 0.00669437999014, 1.4e-9);
}

TEST(Wgs84, RadiiOfCurvatureMatchTheABForms) {
  EXPECT_DOUBLE_EQ(md::prime_vertical_radius(0.0), kA);
  EXPECT_NEAR(md::meridian_radius(0.0), kB * kB / kA, 1e-8);
  EXPECT_NEAR(md::meridian_radius(kPi / 2), kA * kA / kB, 1e-8);  // equal at the pole
  EXPECT_NEAR(md::prime_vertical_radius(kPi / 2), kA * kA / kB, 1e-8);
  for (double lat_deg = -90; lat_deg <= 90; lat_deg += 7.5) {
    const double lat = md::deg_to_rad(lat_deg);
    EXPECT_NEAR(md::meridian_radius(lat), meridian_radius_ab(lat), 1e-8) << lat_deg;
    EXPECT_NEAR(md::prime_vertical_radius(lat), normal_radius_ab(lat), 1e-8) << lat_deg;
  }
}

TEST(Ecef, KnownPoints) {
  const auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return (a - b).norm() < 1e-8;
  };
  EXPECT_TRUE(near(md::geodetic_to_ecef({0, 0, 0}), {kA, 0, 0}));
  EXPECT_TRUE(near(md::geodetic_to_ecef({0, kPi / 2, 0}), {0, kA, 0}));
  EXPECT_TRUE(near(md::geodetic_to_ecef({0, -kPi, 100}), {-kA - 100, 0, 0}));
  EXPECT_TRUE(near(md::geodetic_to_ecef({kPi / 2, 0.3, 0}), {0, 0, kB}));
  EXPECT_TRUE(near(md::geodetic_to_ecef({-kPi / 2, 0, 10}), {0, 0, -kB - 10}));
  // A point on the ellipsoid satisfies (X^2 + Y^2)/a^2 + Z^2/b^2 = 1.
  const Eigen::Vector3d p = md::geodetic_to_ecef(md::geodetic_from_deg(19.1334, 72.9133));
  EXPECT_NEAR((p.x() * p.x() + p.y() * p.y()) / (kA * kA) + p.z() * p.z() / (kB * kB), 1.0, 1e-15);
  const md::Geodetic pole = md::ecef_to_geodetic({0, 0, kB + 5});
  EXPECT_NEAR(pole.latitude, kPi / 2, 1e-15);
  EXPECT_NEAR(pole.height, 5, 1e-6);
}

TEST(Ecef, RoundTripsOnRandomPoints) {
  const int n = 10 * mast::testing::property_cases();
  std::mt19937_64 rng(4201);
  std::uniform_real_distribution<double> lat(-90, 90), lon(-180, 180), h(-500, 20000);
  double worst_deg = 0, worst_m = 0;
  for (int i = 0; i < n; ++i) {
    const md::Geodetic p = md::geodetic_from_deg(lat(rng), lon(rng), h(rng));
    const Eigen::Vector3d e = md::geodetic_to_ecef(p);
    const md::Geodetic back = md::ecef_to_geodetic(e);
    worst_deg =
        std::max({worst_deg, md::rad_to_deg(std::abs(back.latitude - p.latitude)),
                  // longitude is meaningless at the poles; compare the position instead
                  std::abs(p.latitude) < 1.5 ? lon_diff_deg(back.longitude, p.longitude) : 0.0});
    worst_m = std::max(
        {worst_m, std::abs(back.height - p.height), (md::geodetic_to_ecef(back) - e).norm()});
  }
  std::cout << "[ frames ] ECEF round trip over " << n << " points: " << worst_deg << " deg, "
            << worst_m << " m\n";
  EXPECT_LT(worst_deg, 1e-9);
  EXPECT_LT(worst_m, 1e-6);
}

TEST(Equirectangular, RoundTripsOnRandomPoints) {
  const int n = 10 * mast::testing::property_cases();
  std::mt19937_64 rng(4202);
  std::uniform_real_distribution<double> ref_lat(-89, 89), ref_lon(-180, 180), ref_h(-100, 3000);
  std::uniform_real_distribution<double> offset_m(-20000, 20000), up_m(-200, 2000);
  std::uniform_real_distribution<double> offset_deg(-0.15, 0.15);
  double worst_m = 0, worst_deg = 0;
  for (int i = 0; i < n; ++i) {
    const md::EquirectangularProjection proj =
        md::EquirectangularProjection::from_deg(ref_lat(rng), ref_lon(rng), ref_h(rng));
    // {L} -> GPS -> {L}
    const Eigen::Vector3d local(offset_m(rng), offset_m(rng), up_m(rng));
    worst_m = std::max(worst_m, (proj.to_local(proj.to_geodetic(local)) - local).norm());
    // GPS -> {L} -> GPS, longitudes wrapped (references near +-180 straddle the antimeridian)
    const md::Geodetic& r = proj.reference();
    const md::Geodetic p{r.latitude + md::deg_to_rad(offset_deg(rng)),
                         md::wrap_angle(r.longitude + md::deg_to_rad(offset_deg(rng))),
                         r.height + up_m(rng)};
    const md::Geodetic back = proj.to_geodetic(proj.to_local(p));
    worst_deg = std::max({worst_deg, md::rad_to_deg(std::abs(back.latitude - p.latitude)),
                          lon_diff_deg(back.longitude, p.longitude)});
    worst_m = std::max(worst_m, std::abs(back.height - p.height));
  }
  std::cout << "[ frames ] equirectangular round trip over " << n << " points: " << worst_deg
            << " deg, " << worst_m << " m\n";
  EXPECT_LT(worst_deg, 1e-9);
  EXPECT_LT(worst_m, 1e-6);
}

TEST(Equirectangular, ReferenceMapsToOriginAndAxesPointNorthEastUp) {
  const auto proj = md::EquirectangularProjection::from_deg(19.1334, 72.9133, 14.0);
  EXPECT_EQ(proj.to_local(proj.reference()), Eigen::Vector3d::Zero());
  const md::Geodetic north = proj.to_geodetic(Eigen::Vector3d(100, 0, 0));
  const md::Geodetic up = proj.to_geodetic(Eigen::Vector3d(0, 0, 7));
  EXPECT_GT(north.latitude, proj.reference().latitude);
  EXPECT_EQ(north.longitude, proj.reference().longitude);
  EXPECT_EQ(up.height, 21.0);
  // (4.1), (4.2) read off directly: one degree north is R_M pi/180 metres.
  const md::Geodetic one_deg = md::geodetic_from_deg(20.1334, 73.9133);
  const Eigen::Vector3d l = proj.to_local(one_deg);
  EXPECT_NEAR(l.x(), meridian_radius_ab(md::deg_to_rad(19.1334)) * kPi / 180, 1e-6);
  EXPECT_NEAR(
      l.y(),
      normal_radius_ab(md::deg_to_rad(19.1334)) * std::cos(md::deg_to_rad(19.1334)) * kPi / 180,
      1e-6);
}

// Errata 4: the thesis prints lon = lon* - y / (R_PV cos(lat*)) * 180/pi.
TEST(Equirectangular, MovingEastIncreasesLongitudeAndTheThesisSignFails) {
  const auto proj = md::EquirectangularProjection::from_deg(19.1334, 72.9133);
  const double lon0 = proj.reference().longitude;
  const Eigen::Vector2d east(0.0, 100.0);
  const md::Geodetic p = proj.to_geodetic(east);
  EXPECT_GT(p.longitude, lon0);
  EXPECT_GT(proj.to_local(md::Geodetic{p.latitude, lon0 + 1e-6, 0}).y(), 0.0);
  EXPECT_LT((proj.to_local(p).head<2>() - east).norm(), 1e-8);  // one ulp of lat is 1.4 nm

  // The literal (4.4), in degrees as printed, sends the unit west: the round trip is off by 2y.
  const double lat0_deg = 19.1334, lon0_deg = 72.9133;
  const double r_pv = md::prime_vertical_radius(md::deg_to_rad(lat0_deg));
  const double lon_literal_deg =
      lon0_deg - east.y() / (r_pv * std::cos(md::deg_to_rad(lat0_deg))) * 180 / kPi;
  EXPECT_LT(lon_literal_deg, lon0_deg);
  const Eigen::Vector3d literal_back =
      proj.to_local(md::geodetic_from_deg(lat0_deg, lon_literal_deg));
  EXPECT_NEAR(literal_back.y(), -100.0, 1e-6);
  EXPECT_GT((literal_back.head<2>() - east).norm(), 199.0);
}

// Known pairs against GeographicLib 2.0 (C. Karney, geodesic inverse problem) on the ellipsoid
// with the thesis's radii, computed offline: distance s12 (m) and azimuth at the reference (deg).
// The projection's own error on a baseline (x north, y east) is about |x y| tan|lat*| / R.
TEST(Equirectangular, AgreesWithGeodesicsOnShortBaselines) {
  struct Pair {
    double lat0, lon0, lat, lon, s12, azi1_deg;
  };
  const std::vector<Pair> pairs = {
      {19.1334, 72.9133, 19.1361, 72.9162, 427.096207, 45.590249988},      // IIT Bombay
      {-37.9105, 145.1362, -37.9075, 145.134, 385.109259, -30.158046838},  // Monash Clayton
      {60.0, 10.0, 60.004, 10.012, 804.309235, 56.347636330},
      {-16.5, 179.999, -16.497, -179.998, 461.310421, 43.973115168},  // antimeridian
      {0.0, 0.0, 0.005, -0.004, 709.886769, -38.847676697},
  };
  for (const Pair& q : pairs) {
    const auto proj = md::EquirectangularProjection::from_deg(q.lat0, q.lon0);
    const Eigen::Vector3d l = proj.to_local(md::geodetic_from_deg(q.lat, q.lon));
    const double d = l.head<2>().norm();
    const double expected_error =
        1.5 * std::abs(l.x() * l.y()) * std::abs(std::tan(md::deg_to_rad(q.lat0))) / kA +
        10 * d * d * d / (kA * kA) + 1e-5;
    const double az = md::deg_to_rad(q.azi1_deg);
    EXPECT_NEAR(d, q.s12, expected_error) << q.lat0 << ", " << q.lon0;
    EXPECT_NEAR(l.x(), q.s12 * std::cos(az), expected_error) << q.lat0 << ", " << q.lon0;
    EXPECT_NEAR(l.y(), q.s12 * std::sin(az), expected_error) << q.lat0 << ", " << q.lon0;
  }
}

// Along a meridian or a parallel the osculating sphere has radius R_M or R_N, so a haversine
// on it is an independent measure of the same 1 km baseline.
TEST(Equirectangular, AgreesWithHaversineAlongMeridiansAndParallels) {
  for (double lat_deg : {-70.0, -37.9105, 0.0, 19.1334, 45.0, 80.0}) {
    const double lat = md::deg_to_rad(lat_deg), lon = md::deg_to_rad(72.9133);
    const md::EquirectangularProjection proj(md::Geodetic{lat, lon, 0});
    const double dlat = 1000 / meridian_radius_ab(lat);
    const double dlon = 1000 / (normal_radius_ab(lat) * std::cos(lat));
    const double north = proj.to_local(md::Geodetic{lat + dlat, lon, 0}).x();
    const double east = proj.to_local(md::Geodetic{lat, lon + dlon, 0}).y();
    EXPECT_NEAR(north, haversine(lat, lon, lat + dlat, lon, meridian_radius_ab(lat + dlat / 2)),
                1e-3)
        << lat_deg;
    // Over 1 km the parallel and the great circle differ by d^3 tan^2(lat) / (24 R^2) < 1 mm.
    EXPECT_NEAR(east, haversine(lat, lon, lat, lon + dlon, normal_radius_ab(lat)), 1e-3) << lat_deg;
  }
}

TEST(Equirectangular, PhysicalAndVirtualUnitsShareTheArenaFrame) {
  const auto arena = md::EquirectangularProjection::from_deg(19.1334, 72.9133);
  // A physical unit whose GPS fix is 30 m north, 40 m east of the reference, and a virtual one
  // simulated at the same place: they must coincide in {S}.
  const md::Geodetic fix = arena.to_geodetic(Eigen::Vector2d(30, 40));
  const auto team = md::team_in_arena_frame(arena, {fix, arena.reference()},
                                            {Eigen::Vector2d(30, 40), Eigen::Vector2d(-5, 2)});
  ASSERT_EQ(team.size(), 4u);
  EXPECT_LT((team[0] - team[2]).norm(), 1e-8);
  EXPECT_LT(team[1].norm(), 1e-12);
  EXPECT_EQ(team[3], Eigen::Vector2d(-5, 2));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(error_of([&] {
                         md::team_in_arena_frame(arena, {fix, {nan, 0, 0}}, {});
                       }),
                       "physical unit 1: point latitude"));
  EXPECT_TRUE(contains(error_of([&] {
                         md::team_in_arena_frame(arena, {}, {Eigen::Vector2d(0, 0), {nan, 1}});
                       }),
                       "virtual unit 1"));
}

TEST(Frames, InvalidInputNamesQuantityValueAndLimit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::string m = error_of([] { md::geodetic_from_deg(91.0, 0.0); });
  EXPECT_TRUE(contains(m, "latitude") && contains(m, "91 deg") && contains(m, "[-90, 90] deg"))
      << m;
  m = error_of([] { md::geodetic_from_deg(-90.5, 0.0); });
  EXPECT_TRUE(contains(m, "latitude") && contains(m, "-90.5 deg")) << m;
  m = error_of([&] { md::geodetic_from_deg(10.0, nan); });
  EXPECT_TRUE(contains(m, "longitude = nan rad") &&
              contains(m, "not finite; it must lie in [-pi, pi]"))
      << m;
  m = error_of([&] { md::geodetic_from_deg(10.0, 20.0, inf); });
  EXPECT_TRUE(contains(m, "height = inf")) << m;
  // Degrees passed where radians belong: 72.9 "rad" is no longitude.
  m = error_of([] { md::EquirectangularProjection(md::Geodetic{0.33, 72.9133, 0}); });
  EXPECT_TRUE(contains(m, "reference longitude = 72.9133 rad") && contains(m, "[-pi, pi]")) << m;
  m = error_of([] { md::EquirectangularProjection::from_deg(90.0, 0.0); });
  EXPECT_TRUE(contains(m, "pole")) << m;
  EXPECT_NO_THROW(md::geodetic_from_deg(90.0, 180.0));

  const auto proj = md::EquirectangularProjection::from_deg(89.9, 0.0);
  m = error_of([&] { proj.to_geodetic(Eigen::Vector2d(20000, 0)); });
  EXPECT_TRUE(contains(m, "north offset x = 20000 m") && contains(m, "[-90, 90] deg")) << m;
  m = error_of([&] { proj.to_geodetic(Eigen::Vector2d(0, 1e6)); });
  EXPECT_TRUE(contains(m, "east offset y = 1000000 m") && contains(m, "half the parallel")) << m;
  m = error_of([&] { proj.to_geodetic(Eigen::Vector3d(0, 0, nan)); });
  EXPECT_TRUE(contains(m, "not finite")) << m;
  m = error_of([&] { proj.to_local(md::Geodetic{2.0, 0, 0}); });
  EXPECT_TRUE(contains(m, "point latitude = 2 rad") && contains(m, "[-pi/2, pi/2]")) << m;
  m = error_of([] { md::ecef_to_geodetic(Eigen::Vector3d(1, 2, 3)); });
  EXPECT_TRUE(contains(m, "centre")) << m;
  m = error_of([&] { md::ecef_to_geodetic(Eigen::Vector3d(kA, inf, 0)); });
  EXPECT_TRUE(contains(m, "not finite")) << m;
}

TEST(VehicleFrame, RotationIsEquation31) {
  const double yaw = 0.4;
  const Eigen::Matrix3d r = md::rotation_vehicle_to_local(yaw);
  // (3.1) entry by entry.
  EXPECT_EQ(r(0, 0), std::cos(yaw));
  EXPECT_EQ(r(0, 1), std::sin(yaw));
  EXPECT_EQ(r(1, 0), -std::sin(yaw));
  EXPECT_EQ(r(1, 1), std::cos(yaw));
  EXPECT_EQ(r(2, 2), 1.0);
  EXPECT_EQ(r(0, 2), 0.0);
  EXPECT_EQ(r(2, 0), 0.0);
  // Heading hold at yaw 0 (thesis 3.3.1): {V} and {L} coincide, pitch drives X^L, roll Y^L.
  EXPECT_EQ(md::rotation_vehicle_to_local(0.0), Eigen::Matrix3d::Identity());
  // X^V seen from {L}: a quarter turn sends it to -Y^L, the convention (3.1) fixes.
  const Eigen::Vector3d x_v = md::rotation_vehicle_to_local(kPi / 2) * Eigen::Vector3d::UnitX();
  EXPECT_LT((x_v - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);

  std::mt19937_64 rng(4203);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < mast::testing::property_cases(); ++i) {
    const double a = angle(rng), b = angle(rng);
    const Eigen::Matrix3d ra = md::rotation_vehicle_to_local(a);
    EXPECT_LT((ra.transpose() * ra - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(ra.determinant(), 1.0, 1e-14);
    EXPECT_LT((ra * md::rotation_vehicle_to_local(b) - md::rotation_vehicle_to_local(a + b)).norm(),
              1e-14);
    EXPECT_LT((md::rotation_local_to_vehicle(a) * ra - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  }
  // Templated on the scalar: float runs the same formula.
  EXPECT_NEAR(md::rotation_vehicle_to_local(0.4f)(0, 1), std::sin(0.4f), 1e-7f);
}
