#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mast/common/csv_table.hpp"

using mast::common::CsvTable;

TEST(CsvTable, RoundTripsDoublesExactly) {
  CsvTable t({"t", "x"});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 500; ++i) t.add_row({u(rng), u(rng) * 1e-9});
  t.add_row({0.1, -0.0});
  const CsvTable back = CsvTable::parse(t.to_csv(), "mem");
  ASSERT_EQ(back.rows(), t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    EXPECT_EQ(back.at(r, "t"), t.at(r, "t"));
    EXPECT_EQ(back.at(r, "x"), t.at(r, "x"));
  }
}

TEST(CsvTable, ErrorsNameSourceLineAndColumn) {
  try {
    CsvTable::parse("t,x\n1,2\n3,abc\n", "data.csv");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("data.csv:3: column 'x': 'abc' is not a number"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(CsvTable::parse("t,x\n1\n", "d.csv"), std::invalid_argument);
  EXPECT_THROW(CsvTable::parse("", "d.csv"), std::invalid_argument);
}

TEST(CsvTable, UnknownColumnListsKnownOnes) {
  CsvTable t({"a", "b"});
  try {
    t.column("c");
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("columns: a, b"), std::string::npos);
  }
  EXPECT_THROW(t.add_row({1.0}), std::invalid_argument);
}
