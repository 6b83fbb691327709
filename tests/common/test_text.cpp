// The bottom floor's formatting and tokenizer against hand-written expectations and round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mast/common/assert.hpp"
#include "mast/common/csv_fields.hpp"
#include "mast/common/csv_table.hpp"
#include "mast/common/text.hpp"
#include "tests/support/error_of.hpp"

namespace mc = mast::common;
using mast::testing::error_of;

namespace {
::testing::AssertionResult HasSubstr(const char*, const char*, const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}
}  // namespace

TEST(Text, ShortestReadsBackAndIsShort) {
  EXPECT_EQ(mc::shortest(0.1), "0.1");
  EXPECT_EQ(mc::shortest(1e-9), "1e-09");
  EXPECT_EQ(mc::shortest(-2.5), "-2.5");
  EXPECT_EQ(mc::shortest(1e6), "1000000");
  EXPECT_EQ(mc::shortest(2.5e-4), "0.00025");
  EXPECT_EQ(mc::shortest(0.0), "0");
  EXPECT_EQ(mc::shortest(3e20), "3e+20");
  EXPECT_EQ(mc::shortest(std::numeric_limits<double>::infinity()), "inf");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6), e(-30, 30);
  for (int i = 0; i < 1000; ++i) {
    const double v = u(rng) * std::pow(10.0, e(rng) / 3);
    EXPECT_EQ(std::stod(mc::shortest(v)), v);
  }
}

TEST(Text, FixedRoundsAndMarksNaN) {
  EXPECT_EQ(mc::fixed(2.345, 1), "2.3");
  EXPECT_EQ(mc::fixed(2.355, 2), "2.35");  // 2.355 is 2.35499999... in binary
  EXPECT_EQ(mc::fixed(-0.5, 0), "-0");
  EXPECT_EQ(mc::fixed(std::nan(""), 3), "-");
  EXPECT_EQ(mc::fixed(1e300, 1).size(), 303u);
}

TEST(Text, JoinsLists) {
  EXPECT_EQ(mc::join(std::vector<std::string>{}), "");
  EXPECT_EQ(mc::join(std::vector<std::string>{"a"}), "a");
  EXPECT_EQ(mc::join(std::vector<std::string>{"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(mc::join(std::vector<std::string>{"a", "b"}, " | "), "a | b");
  EXPECT_EQ(mc::join(std::vector<int>{3, -1}), "3, -1");
  EXPECT_EQ(mc::quoted_list({"x", "y"}), "\"x\", \"y\"");
  EXPECT_EQ(mc::at_line("f.csv", 12), "f.csv:12: ");
}

// One word for the shell, whatever it holds: /bin/sh gives back the text itself.
TEST(Text, ShellQuoteRoundTripsThroughTheShell) {
  EXPECT_EQ(mc::shell_quote("it's"), "'it'\\''s'");
  for (const std::string s : {"plain", "two words", "it's", "$HOME `x` \"q\" \\ ; |", ""}) {
    const std::string cmd = "printf %s " + mc::shell_quote(s);
    FILE* p = ::popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    EXPECT_EQ(::pclose(p), 0);
    EXPECT_EQ(out, s);
  }
}

TEST(CsvFields, LinesAreNumberedAndCarriageReturnsDropped) {
  std::vector<std::pair<std::string, std::size_t>> seen;
  mc::for_each_line("a\r\n\nb\nc", [&](std::string_view l, std::size_t n) { seen.emplace_back(std::string(l), n); });
  const std::vector<std::pair<std::string, std::size_t>> want = {{"a", 1}, {"", 2}, {"b", 3}, {"c", 4}};
  EXPECT_EQ(seen, want);
}

TEST(CsvFields, StreamLinesEqualTheTextsLinesForEveryChunkSize) {
  using Seen = std::vector<std::pair<std::string, std::size_t>>;
  for (const std::string text : {"a\r\n\nbb\nccc", "x,1\r\ny,2\r\n", "", "\n\n", "one line"}) {
    Seen want;
    mc::for_each_line(text, [&](std::string_view l, std::size_t n) { want.emplace_back(std::string(l), n); });
    for (std::size_t chunk : {1, 2, 3, 7, 64}) {
      std::istringstream in(text);
      Seen seen;
      mc::for_each_stream_line(in, [&](std::string_view l, std::size_t n) { seen.emplace_back(std::string(l), n); }, chunk);
      EXPECT_EQ(seen, want) << "chunk " << chunk << " of '" << text << "'";
    }
  }
}

TEST(CsvFields, SplitsQuotedFieldsHoldingCommasAndQuotes) {
  using V = std::vector<std::string>;
  EXPECT_EQ(mc::split_csv(" a , b,,c ", "f", 1), (V{"a", "b", "", "c"}));
  EXPECT_EQ(mc::split_csv("1,\"US-101, northbound\",3", "f", 1), (V{"1", "US-101, northbound", "3"}));
  EXPECT_EQ(mc::split_csv("\"say \"\"hi\"\"\" , x", "f", 1), (V{"say \"hi\"", "x"}));
  EXPECT_EQ(mc::split_csv("\"\"", "f", 1), (V{""}));
  EXPECT_EQ(mc::split_csv("a,", "f", 1), (V{"a", ""}));
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([] { mc::split_csv("1,\"open", "g.csv", 4); }),
                      "g.csv:4:3: quoted field has no closing quote");
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([] { mc::split_csv("\"a\"b,c", "g.csv", 2); }),
                      "g.csv:2:4: text after the closing quote of a field");
  EXPECT_EQ(mc::split_whitespace("  1\t2   3 \r"), (V{"1", "2", "3"}));
}

TEST(CsvFields, QuotingRoundTrips) {
  for (const std::string s : {"plain", "a,b", "say \"hi\"", " edge", "", "tab\t"}) {
    const auto back = mc::split_csv(mc::csv_quote(s) + "," + mc::csv_quote(s), "f", 1);
    ASSERT_EQ(back.size(), 2u) << s;
    EXPECT_EQ(back[0], s);
    EXPECT_EQ(back[1], s);
  }
}

TEST(CsvFields, NumbersAreWholeFields) {
  double v = 0;
  EXPECT_TRUE(mc::parse_number("-1.5e3", v));
  EXPECT_EQ(v, -1500.0);
  EXPECT_FALSE(mc::parse_number("", v));
  EXPECT_FALSE(mc::parse_number("1.5m", v));
  EXPECT_FALSE(mc::parse_number("abc", v));
}

TEST(CsvFields, HeaderFindsRequiresAndRejectsDuplicates) {
  const mc::CsvHeader h({"\xEF\xBB\xBFt", "x", "y"}, "h.csv", 3);
  EXPECT_EQ(h.find("t"), 0u);  // the byte order mark is gone
  EXPECT_EQ(h.find("y"), 2u);
  EXPECT_EQ(h.find("z"), std::string::npos);
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([&] { h.require("z", {"t", "z"}); }),
                      "h.csv:3: missing required column 'z' (header: t, x, y; required: t, z)");
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([] { mc::CsvHeader({"a", "b", "a"}, "d.csv", 1); }),
                      "d.csv:1: column 'a' appears twice (fields 1 and 3)");
}

TEST(CsvTableText, TextColumnsRoundTripBesideNumbers) {
  mc::CsvTable t({"parameter", "estimate", "note"}, {"parameter", "note"});
  t.add_cells({std::string("k_x"), 0.25, std::string("at bound, upper")});
  t.add_cells({std::string("g_y"), -1e-12, std::string("")});
  const std::string csv = t.to_csv();
  EXPECT_EQ(csv, "parameter,estimate,note\nk_x,0.25,\"at bound, upper\"\ng_y,-1e-12,\n");
  const mc::CsvTable back = mc::CsvTable::parse(csv, "e.csv", {"parameter", "note"});
  EXPECT_EQ(back.text_column("parameter"), (std::vector<std::string>{"k_x", "g_y"}));
  EXPECT_EQ(back.text_column("note")[0], "at bound, upper");
  EXPECT_EQ(back.column("estimate")[1], -1e-12);
  EXPECT_TRUE(back.is_text("note"));
  EXPECT_FALSE(back.is_text("estimate"));
  // Without naming it as text, a text column is an error on its line and column.
  EXPECT_PRED_FORMAT2(HasSubstr, error_of([&] { mc::CsvTable::parse(csv, "e.csv"); }),
                      "e.csv:2: column 'parameter': 'k_x' is not a number");
  EXPECT_THROW(back.column("parameter"), std::invalid_argument);
  EXPECT_THROW(back.text_column("estimate"), std::invalid_argument);
  EXPECT_THROW(t.add_row({1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(t.add_cells({1.0, 2.0, std::string("x")}), std::invalid_argument);
  EXPECT_THROW(mc::CsvTable({"a"}, {"b"}), std::out_of_range);
}

// Programmer errors are not bad input: MAST_ASSERT throws InternalError, which a caller that
// handles std::invalid_argument (exit code 2, Python ValueError) does not take for one.
TEST(Assert, BrokenInvariantIsAnInternalErrorNamingPlaceAndCondition) {
  const int n = 3;
  try {
    MAST_ASSERT(n == 4, "n is " + std::to_string(n));
    FAIL() << "no exception";
  } catch (const std::invalid_argument&) {
    FAIL() << "an invariant was reported as bad input";
  } catch (const mc::InternalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("tests/common/test_text.cpp:"), std::string::npos) << m;
    EXPECT_NE(m.find("n is 3 [n == 4 failed]"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(MAST_ASSERT(n == 3, "never built"));
}
