#pragma once
// Text for messages and reports, written once for every folder: numbers as a file would hold
// them, fixed-point numbers for tables, lists of names, and the "file:line: " prefix.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace mast::common {

/// The shortest text that reads back to the same double: plain digits for magnitudes in
/// [1e-4, 1e15) ("0.1", "1000000"), the exponent form otherwise ("1e-09", "0", "inf", "nan").
std::string shortest(double v);

/// Fixed-point text with `digits` decimals; "-" for NaN (a quantity a run did not reach).
std::string fixed(double v, int digits = 2);

/// The items joined by `separator`: join({"a", "b"}) is "a, b".
std::string join(const std::vector<std::string>& items, std::string_view separator = ", ");

/// join() of the names, each in double quotes: "\"a\", \"b\"".
std::string quoted_list(const std::vector<std::string>& items);

/// join() of integers.
std::string join(const std::vector<int>& items, std::string_view separator = ", ");

/// The text as one word for a POSIX shell: in single quotes, each ' written as '\''.
std::string shell_quote(std::string_view text);

/// "source:line: "
std::string at_line(std::string_view source, std::size_t line);

}  // namespace mast::common
