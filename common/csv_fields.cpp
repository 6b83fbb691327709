#include "mast/common/csv_fields.hpp"

#include <charconv>
#include <stdexcept>
#include <system_error>

#include "mast/common/text.hpp"

namespace mast::common {

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split_csv(std::string_view line, std::string_view source, std::size_t line_no) {
  std::vector<std::string> out;
  std::size_t i = 0;
  const auto fail = [&](std::size_t at, const std::string& what) {
    throw std::invalid_argument(std::string(source) + ":" + std::to_string(line_no) + ":" +
                                std::to_string(at + 1) + ": " + what);
  };
  while (true) {
    // One field, starting at i.
    std::size_t b = i;
    while (b < line.size() && (line[b] == ' ' || line[b] == '\t')) ++b;
    if (b < line.size() && line[b] == '"') {
      std::string field;
      std::size_t k = b + 1;
      while (true) {
        if (k >= line.size()) fail(b, "quoted field has no closing quote");
        if (line[k] == '"') {
          if (k + 1 < line.size() && line[k + 1] == '"') {
            field += '"';
            k += 2;
            continue;
          }
          ++k;
          break;
        }
        field += line[k++];
      }
      while (k < line.size() && (line[k] == ' ' || line[k] == '\t' || line[k] == '\r')) ++k;
      if (k < line.size() && line[k] != ',') fail(k, "text after the closing quote of a field");
      out.push_back(std::move(field));
      if (k >= line.size()) break;
      i = k + 1;
      continue;
    }
    const std::size_t e = line.find(',', i);
    out.emplace_back(trim(line.substr(i, e == std::string_view::npos ? std::string_view::npos : e - i)));
    if (e == std::string_view::npos) break;
    i = e + 1;
  }
  return out;
}

std::vector<std::string> split_whitespace(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (true) {
    i = line.find_first_not_of(" \t\r", i);
    if (i == std::string_view::npos) break;
    const std::size_t e = line.find_first_of(" \t\r", i);
    out.emplace_back(line.substr(i, e == std::string_view::npos ? std::string_view::npos : e - i));
    if (e == std::string_view::npos) break;
    i = e;
  }
  return out;
}

bool parse_number(std::string_view field, double& value) {
  if (field.empty()) return false;
  const auto res = std::from_chars(field.data(), field.data() + field.size(), value);
  return res.ec == std::errc() && res.ptr == field.data() + field.size();
}

std::string csv_quote(std::string_view field) {
  const bool needs = field.find_first_of(",\"\n\r") != std::string_view::npos ||
                     (!field.empty() && (field.front() == ' ' || field.front() == '\t' ||
                                         field.back() == ' ' || field.back() == '\t'));
  if (!needs) return std::string(field);
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

std::string duplicate_column(const std::vector<std::string>& names) {
  for (std::size_t c = 0; c < names.size(); ++c)
    for (std::size_t d = 0; d < c; ++d)
      if (names[d] == names[c])
        return "column '" + names[c] + "' appears twice (fields " + std::to_string(d + 1) + " and " +
               std::to_string(c + 1) + ")";
  return {};
}

std::string missing_column(std::string_view name, const std::vector<std::string>& header,
                           const std::vector<std::string>& required) {
  return "missing required column '" + std::string(name) + "' (header: " + join(header) + "; required: " +
         join(required) + ")";
}

CsvHeader::CsvHeader(std::vector<std::string> names, std::string source, std::size_t line)
    : names_(std::move(names)), source_(std::move(source)), line_(line) {
  if (!names_.empty() && names_.front().rfind("\xEF\xBB\xBF", 0) == 0) names_.front().erase(0, 3);
  if (const std::string twice = duplicate_column(names_); !twice.empty())
    throw std::invalid_argument(at_line(source_, line_) + twice);
}

std::size_t CsvHeader::find(std::string_view name) const {
  for (std::size_t c = 0; c < names_.size(); ++c)
    if (names_[c] == name) return c;
  return std::string::npos;
}

std::size_t CsvHeader::require(std::string_view name, const std::vector<std::string>& required) const {
  const std::size_t c = find(name);
  if (c == std::string::npos) throw std::invalid_argument(at_line(source_, line_) + missing_column(name, names_, required));
  return c;
}

}  // namespace mast::common
