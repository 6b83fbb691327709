// The SUMO FCD reader on small files written here as sumo --fcd-output writes them: text ids
// to integers with names, front bumper to centre along the heading (degrees clockwise from
// north), projection on a given axis and on the principal axis, and every malformed input
// rejected at its line (and column where the tag is on one line).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "mast/fitting/traffic_data/fcd_reader.hpp"
#include "mast/fitting/traffic_data/trajectory_set.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/has_substr.hpp"

namespace mf = mast::fitting;
using mast::testing::error_of;
using mast::testing::HasSubstr;

namespace {

const std::string kPrologue = R"(<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2024-05-02 10:00:00 by Eclipse SUMO sumo Version 1.19.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
    <fcd-output value="fcd.xml"/>
</configuration>
-->

<fcd-export xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/fcd_file.xsd">
)";  // 9 lines; the first timestep is on line 10

std::string vehicle(const std::string& id, double x, double y, double angle, const std::string& type, double speed) {
  std::ostringstream s;
  s.precision(17);
  s << "        <vehicle id=\"" << id << "\" x=\"" << x << "\" y=\"" << y << "\" angle=\"" << angle << "\" type=\"" << type
    << "\" speed=\"" << speed << "\" pos=\"5.10\" lane=\"E0_0\" slope=\"0.00\"/>\n";
  return s.str();
}

// Two vehicles eastwards (angle 90), a car and a truck, three timesteps of 1 s.
std::string eastwards() {
  std::string s = kPrologue;
  for (int k = 0; k < 3; ++k) {
    s += "    <timestep time=\"" + std::to_string(k) + ".00\">\n";
    s += vehicle("flow0.0", 100 + 10 * k, 50.0, 90, "DEFAULT_VEHTYPE", 10);
    s += vehicle("truck&amp;1", 80 + 8 * k, 46.8, 90, "truck", 8);
    s += "    </timestep>\n";
  }
  return s + "</fcd-export>\n";
}

mf::TrajectorySet parse(const std::string& text, const mf::FcdOptions& o = {}) {
  std::istringstream in(text);
  return mf::parse_fcd(in, "fcd.xml", o);
}
std::string error(const std::string& text, const mf::FcdOptions& o = {}) {
  return error_of([&] { parse(text, o); });
}

}  // namespace

TEST(FcdReader, GivenAxisFrontToCentreNamesAndTypes) {
  mf::FcdOptions o;
  o.road_origin = {0.0, 52.0};  // on the left (north) edge of an eastward road
  o.road_direction = {1.0, 0.0};
  o.type_lengths = {{"truck", 12.0}};
  const auto set = parse(eastwards(), o);
  ASSERT_EQ(set.vehicles.size(), 2u);
  EXPECT_EQ(set.names, (std::vector<std::string>{"flow0.0", "truck&1"}));
  EXPECT_EQ(set.class_names, (std::vector<std::string>{"DEFAULT_VEHTYPE", "truck"}));
  const auto& car = set.vehicle(0);
  EXPECT_EQ(car.t, (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_DOUBLE_EQ(car.y[1], 110.0 - 5.0 / 2);  // default length 5 m
  EXPECT_NEAR(car.x[1], 52.0 - 50.0, 1e-12);
  EXPECT_DOUBLE_EQ(car.vy[0], 10.0);
  EXPECT_NEAR(car.vx[0], 0.0, 1e-12);
  EXPECT_EQ(car.length, 5.0);
  EXPECT_EQ(car.width, 1.8);
  EXPECT_EQ(car.line, (std::vector<std::size_t>{11, 15, 19}));
  const auto& truck = set.vehicle(1);
  EXPECT_DOUBLE_EQ(truck.y[2], 96.0 - 12.0 / 2);
  EXPECT_NEAR(truck.x[2], 52.0 - 46.8, 1e-12);
  EXPECT_EQ(truck.vehicle_class, 1);
  EXPECT_EQ(truck.length, 12.0);
  EXPECT_NEAR(set.road_width, (52.0 - 46.8) + 1.8 / 2 + 0.5, 1e-12);  // farthest footprint + margin
  // Round trip through mast's CSV (names are not part of it).
  const auto back = mf::parse_trajectories(mf::to_table(set).to_csv(), "back.csv");
  EXPECT_EQ(back.vehicles[1].y, truck.y);
  EXPECT_EQ(back.vehicles[1].vx, truck.vx);

  // A per-type width replaces the default for that type only, and widens the road with it.
  o.type_widths = {{"truck", 2.5}};
  const auto wide = parse(eastwards(), o);
  EXPECT_EQ(wide.vehicle(1).width, 2.5);
  EXPECT_EQ(wide.vehicle(0).width, 1.8);
  EXPECT_NEAR(wide.road_width, (52.0 - 46.8) + 2.5 / 2 + 0.5, 1e-12);
}

TEST(FcdReader, HeadingIsClockwiseFromNorth) {
  // Heading 30 deg: h = (sin 30, cos 30). Front at s h, centre at (s - L/2) h.
  const double a = 30 * M_PI / 180, hx = std::sin(a), hy = std::cos(a);
  std::string s = kPrologue;
  for (int k = 0; k < 2; ++k) {
    s += "<timestep time=\"" + std::to_string(k) + "\">\n";
    s += vehicle("v", (20.0 + 7 * k) * hx, (20.0 + 7 * k) * hy, 30, "car", 7);
    s += "</timestep>\n";
  }
  s += "</fcd-export>\n";
  mf::FcdOptions o;
  o.road_origin = {0.0, 0.0};
  o.road_direction = {hx * 3, hy * 3};  // any length
  o.default_length = 4.0;
  const auto v = parse(s, o).vehicles.at(0);
  EXPECT_NEAR(v.y[0], 20.0 - 4.0 / 2, 1e-12);
  EXPECT_NEAR(v.y[1], 27.0 - 4.0 / 2, 1e-12);
  EXPECT_NEAR(v.x[0], 0.0, 1e-12);
  EXPECT_NEAR(v.vy[0], 7.0, 1e-12);
  EXPECT_NEAR(v.vx[0], 0.0, 1e-12);
}

TEST(FcdReader, PrincipalAxisAlongTheMotion) {
  // Westwards (angle 270), side by side: the axis points to -x, y starts at the most upstream
  // centre, and the left edge (south, -y, for a driver going west) is the footprints' plus the
  // margin.
  std::string s = kPrologue;
  for (int k = 0; k < 3; ++k) {
    s += "<timestep time=\"" + std::to_string(0.5 * k) + "\">\n";
    s += vehicle("a", 500 - 5 * k, 10.0, 270, "car", 10);
    s += vehicle("b", 500 - 5 * k, 13.5, 270, "car", 10);
    s += "</timestep>\n";
  }
  s += "</fcd-export>\n";
  const auto set = parse(s);
  const auto& a = set.vehicle(0);
  const auto& b = set.vehicle(1);
  EXPECT_NEAR(a.y[0], 0.0, 1e-9);  // first centres (502.5, 10) and (502.5, 13.5): most upstream
  EXPECT_NEAR(b.y[0], 0.0, 1e-9);
  EXPECT_NEAR(a.y[2], 502.5 - 492.5, 1e-9);
  EXPECT_NEAR(a.vy[1], 10.0, 1e-9);
  EXPECT_NEAR(a.vx[1], 0.0, 1e-9);
  EXPECT_NEAR(b.x[0] - a.x[0], 3.5, 1e-9);  // a is 3.5 m to the left (south) of b
  EXPECT_NEAR(a.x[0], 0.5 + 1.8 / 2, 1e-9);
  EXPECT_NEAR(set.road_width, 3.5 + 1.8 + 2 * 0.5, 1e-9);
}

TEST(FcdReader, MalformedXmlNamesLineAndColumn) {
  const std::string head = kPrologue + "<timestep time=\"0.00\">\n";  // timestep on line 10
  const std::string ok = vehicle("v", 1, 2, 90, "car", 3);
  const std::string tail = "</timestep>\n</fcd-export>\n";
  const std::string unquoted = "<vehicle id=\"v\" x=1.0 y=\"2\" angle=\"90\" speed=\"3\"/>\n";
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + unquoted + tail),
                      "fcd.xml:11:" + std::to_string(unquoted.find("1.0") + 1) + ": attribute 'x' of <vehicle>: the value is not in quotes");
  const std::string no_eq = "<vehicle id=\"v\" x \"1\"/>\n";
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + no_eq + tail),
                      "fcd.xml:11:" + std::to_string(no_eq.find("x ") + 1) + ": attribute 'x' of <vehicle> has no '=' and value");
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + "<vehicle id=\"v\" x=\"1\"\n"),
                      "fcd.xml:11: tag not closed by '>' before the end of the file");
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + "<vehicle id=\"v\" x=\"1\" y=\"2\" angle=\"90\" speed=\"fast\"/>\n" + tail),
                      "attribute 'speed' of <vehicle>: 'fast' is not a number");
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + "<vehicle id=\"v\" x=\"1\" y=\"2\" speed=\"3\"/>\n" + tail),
                      "fcd.xml:11: <vehicle> has no attribute 'angle'");
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + "<vehicle id=\"a&b;\" x=\"1\" y=\"2\" angle=\"0\" speed=\"3\"/>\n" + tail),
                      "fcd.xml:11:15: unknown entity '&b;' in an attribute value");
  // Time not increasing, a vehicle twice at one time.
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + ok + "</timestep>\n<timestep time=\"0.00\">\n" + ok + tail),
                      "fcd.xml:13: <timestep> time 0 s is not after 0 s on line 10; time must be strictly increasing");
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + ok + ok + tail), "fcd.xml:12: vehicle 'v' twice at time 0 s, first on line 11");
  // Structure: unclosed and mismatched elements, the root, a vehicle outside a timestep, text.
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + ok + "</fcd-export>\n"),
                      "fcd.xml:12:1: closing tag </fcd-export> does not match <timestep> opened on line 10");
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + ok), "fcd.xml:10: element <timestep> is not closed before the end of the file");
  EXPECT_PRED_FORMAT2(HasSubstr, error("<fcd>\n</fcd>\n"), "fcd.xml:1:1: root element <fcd> is not <fcd-export>");
  EXPECT_PRED_FORMAT2(HasSubstr, error(kPrologue + ok + "</fcd-export>\n"), "fcd.xml:10:9: <vehicle> outside a <timestep>");
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + "veh0 1 2\n" + tail), "fcd.xml:11:1: text 'veh0 1 2' outside a tag");
  EXPECT_PRED_FORMAT2(HasSubstr, error("<fcd-export>\n<!-- open\n"), "fcd.xml:2: comment not closed by '-->'");
  // A tag over several lines is one tag; a single-sample vehicle is dropped but keeps its name.
  const auto set = parse(head + "<vehicle id=\"v\"\n x=\"1\" y=\"2\"\n angle=\"90\" speed=\"3\"/>\n" + vehicle("w", 9, 9, 0, "car", 1) +
                         "</timestep>\n<timestep time=\"0.1\">\n" + vehicle("v", 1.3, 2, 90, "car", 3) + tail);
  ASSERT_EQ(set.vehicles.size(), 1u);
  EXPECT_EQ(set.vehicles[0].line, (std::vector<std::size_t>{11, 17}));
  EXPECT_EQ(set.names, (std::vector<std::string>{"v", "w"}));
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + ok + tail), "fcd.xml: no vehicle with 2 or more samples");
  mf::FcdOptions bad;
  bad.road_origin = {0, 0};
  EXPECT_PRED_FORMAT2(HasSubstr, error(head + ok + tail, bad), "give both as {x, y}");
}
