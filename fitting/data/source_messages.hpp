#pragma once
// Pieces of the error messages that every data reader writes: "file:line: ", numbers as the file
// would have them, lists of names, and the column lookup that blames the header line.
#include <charconv>
#include <stdexcept>
#include <string>
#include <vector>

#include "mast/fitting/data/csv_table.hpp"

namespace mast::fitting {

/// Shortest form that reads back to v, as the file would have it.
inline std::string shortest(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

/// "source:line: "
inline std::string at_line(const std::string& source, std::size_t line) {
  return source + ":" + std::to_string(line) + ": ";
}

/// "a, b, c"
inline std::string comma_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// Index of the column called `name`, or std::string::npos when it is absent and `required`
/// is empty. A duplicate is an error on the header line; so is a missing column when
/// `required` (the schema's required columns, for the message) is not empty.
inline std::size_t column_index(const CsvTable& table, const std::string& name, const std::string& source,
                                const std::vector<std::string>& required = {}) {
  const auto& cols = table.columns();
  std::size_t found = std::string::npos;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (cols[c] != name) continue;
    if (found != std::string::npos)
      throw std::invalid_argument(at_line(source, table.header_line()) + "column '" + name + "' appears twice (fields " +
                                  std::to_string(found + 1) + " and " + std::to_string(c + 1) + ")");
    found = c;
  }
  if (found == std::string::npos && !required.empty())
    throw std::invalid_argument(at_line(source, table.header_line()) + "missing required column '" + name +
                                "' (header: " + comma_list(cols) + "; required: " + comma_list(required) + ")");
  return found;
}

}  // namespace mast::fitting
