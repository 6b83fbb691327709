#include <gtest/gtest.h>

#include <functional>

#include "mast/experiments/config/config_table.hpp"

using mast::experiments::ConfigTable;
using mast::experiments::InputError;
using mast::experiments::Range;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

}  // namespace

TEST(ConfigTable, ReadsTypedValuesWithDefaults) {
  auto c = ConfigTable::parse("a = 1.5\nn = 3\nname = \"x\"\n[t]\nv = [1, 2.5]\n", "cfg.toml");
  EXPECT_DOUBLE_EQ(c.number("a", Range::positive()), 1.5);
  EXPECT_DOUBLE_EQ(c.number("n", Range::any()), 3.0);  // integers are numbers too
  EXPECT_EQ(c.integer("n", Range::between(1, 5)), 3);
  EXPECT_EQ(c.string("name"), "x");
  EXPECT_DOUBLE_EQ(c.number_or("missing", 7.0, Range::any()), 7.0);
  auto t = c.table("t");
  EXPECT_EQ(t.numbers("v", Range::any(), 2, 2), (std::vector<double>{1.0, 2.5}));
  EXPECT_NO_THROW(c.finish());
}

TEST(ConfigTable, UnknownKeyNamesLineColumnAndPath) {
  auto c = ConfigTable::parse("[grid]\nunit_m = 1\n  unti = 2\n", "cfg.toml");
  auto g = c.table("grid");
  g.number("unit_m", Range::positive());
  const std::string msg = error_of([&] { c.finish(); });
  EXPECT_NE(msg.find("cfg.toml:3:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'grid.unti'"), std::string::npos) << msg;
}

TEST(ConfigTable, OutOfRangeNamesKeyValueAndLimit) {
  auto c = ConfigTable::parse("[plant]\naccel = -1\n", "p.toml");
  const std::string msg =
      error_of([&] { c.table("plant").number("accel", Range::positive()); });
  EXPECT_NE(msg.find("p.toml:2:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'plant.accel' = -1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("must be > 0"), std::string::npos) << msg;
}

TEST(ConfigTable, WrongTypeAndMissingKey) {
  auto c = ConfigTable::parse("x = \"fast\"\n", "q.toml");
  EXPECT_NE(error_of([&] { c.number("x", Range::any()); }).find("is a string, expected a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.number("y", Range::any()); }).find("missing required key 'y'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.choice("x", {"slow", "medium"}); }).find("not one of \"slow\""),
            std::string::npos);
}

TEST(ConfigTable, SyntaxErrorHasPosition) {
  const std::string msg = error_of([] { ConfigTable::parse("a = = 1\n", "bad.toml"); });
  EXPECT_NE(msg.find("bad.toml:1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("invalid TOML"), std::string::npos) << msg;
}

TEST(ConfigTable, ArrayElementsAreCheckedOneByOne) {
  auto c = ConfigTable::parse("v = [1, -2, 3]\n", "a.toml");
  const std::string msg = error_of([&] { c.numbers("v", Range::positive()); });
  EXPECT_NE(msg.find("a.toml:1:9: key 'v[1]' = -2 is out of range: must be > 0"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { c.numbers("v", Range::any(), 2, 2); }).find("has 3 elements, expected 2"),
            std::string::npos);
}

TEST(ConfigTable, NonFiniteNumbersAreRejected) {
  auto c = ConfigTable::parse("v = nan\nw = inf\n", "n.toml");
  EXPECT_NE(error_of([&] { c.number("v", Range::any()); }).find("must be finite"), std::string::npos);
  EXPECT_NE(error_of([&] { c.number("w", Range::positive()); }).find("must be > 0"), std::string::npos);
}

TEST(ConfigTable, ArraysOfTablesAreWalkedForUnknownKeys) {
  auto c = ConfigTable::parse("[[p]]\nx = 1\n[[p]]\nx = 2\ny = 3\n", "t.toml");
  for (const auto& p : c.tables("p")) p.number("x", Range::any());
  const std::string msg = error_of([&] { c.finish(); });
  EXPECT_NE(msg.find("unknown key 'p[1].y'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t.toml:5:1"), std::string::npos) << msg;
}

// An error in one element of a long, multi-line array is one line naming the element itself: its
// own line and column, and its index in the key.
TEST(ConfigTable, ElementErrorsAreOneLineAtTheElement) {
  const std::string text =
      "[grid]\n"
      "kx = [\n"
      "  0.0, 1.0,\n"
      "  2.0,\n"
      "       -1, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0\n"
      "]\n"
      "names = [\"a\",\n  3]\n"
      "A = [[1.0, 2.0],\n     [3.0, \"x\"],\n     [5.0]]\n"
      "B = [[1.0, 2.0],\n     [3.0]]\n";
  auto c = ConfigTable::parse(text, "file.toml");
  auto g = c.table("grid");
  const std::string kx = error_of([&] { g.numbers("kx", Range::non_negative()); });
  EXPECT_EQ(kx, "file.toml:5:8: key 'grid.kx[3]' = -1 is out of range: must be >= 0");
  const std::string names = error_of([&] { g.strings("names"); });
  EXPECT_EQ(names, "file.toml:8:3: key 'grid.names[1]' = 3 is an integer, expected a string");
  const std::string a = error_of([&] { g.matrix("A"); });
  EXPECT_EQ(a, "file.toml:10:12: key 'grid.A[1][1]' = \"x\" is a string, expected a number");
  const std::string b = error_of([&] { g.matrix("B"); });
  EXPECT_EQ(b.rfind("file.toml:13:6: key 'grid.B[1]' = [3.0] is a row of 1 elements, row 0 has 2", 0), 0u) << b;
  // A failure of the whole array (its length) prints the array on one line, shortened.
  const std::string whole = error_of([&] { g.numbers("kx", Range::any(), 2, 3); });
  EXPECT_EQ(whole, "file.toml:2:1: key 'grid.kx' = [0.0, 1.0, 2.0, -1, 4.0, 5.0, ... (10 elements)] "
                   "has 10 elements, expected between 2 and 3");
  for (const auto& m : {kx, names, a, b, whole}) EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  // fail_element is there for the callers' own checks of an element.
  const std::string own = error_of([&] { g.fail_element("kx", {2}, "is not allowed here"); });
  EXPECT_EQ(own, "file.toml:4:3: key 'grid.kx[2]' = 2.0 is not allowed here");
}
