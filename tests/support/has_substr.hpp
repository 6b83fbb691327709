#pragma once
// gtest-only substring check (the test targets link GTest without gmock): on failure it prints
// the whole text and the part that is missing. Use as EXPECT_PRED_FORMAT2(HasSubstr, text, part).
#include <gtest/gtest.h>

#include <string>

namespace mast::testing {

inline ::testing::AssertionResult HasSubstr(const char* text_expr, const char* part_expr, const std::string& text,
                                            const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << text_expr << " = \"" << text << "\" does not contain " << part_expr
                                       << " = \"" << part << "\"";
}

}  // namespace mast::testing
