#include "mast/common/text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace mast::common {

std::string shortest(double v) {
  char buf[64];
  // Plain digits between 1e-4 and 1e15 ("1000000", "0.00025"), as a person writes them; the
  // exponent form outside ("1e-09"). Both are the shortest text that reads back to v.
  const double a = std::fabs(v);
  const bool plain = a >= 1e-4 && a < 1e15;
  const auto res = plain ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                         : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "-";
  char buf[400];  // DBL_MAX has 309 digits before the point
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += separator;
    out += items[i];
  }
  return out;
}

std::string quoted_list(const std::vector<std::string>& items) {
  std::vector<std::string> q;
  q.reserve(items.size());
  for (const auto& s : items) q.push_back("\"" + s + "\"");
  return join(q);
}

std::string join(const std::vector<int>& items, std::string_view separator) {
  std::vector<std::string> s;
  s.reserve(items.size());
  for (int i : items) s.push_back(std::to_string(i));
  return join(s, separator);
}

std::string shell_quote(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string at_line(std::string_view source, std::size_t line) {
  return std::string(source) + ":" + std::to_string(line) + ": ";
}

}  // namespace mast::common
