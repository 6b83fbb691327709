#include "mast/fitting/data/csv_table.hpp"

#include <charconv>
#include <stdexcept>
#include <system_error>

namespace mast::fitting {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') out.emplace_back();
    else if (c != '\r') out.back() += c;
  }
  return out;
}

std::string trim(const std::string& s) {
  // '\r' too: a blank line of a CRLF file is blank, not a row with one empty field.
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

CsvTable::CsvTable(std::vector<std::string> columns)
    : columns_(std::move(columns)), data_(columns_.size()) {}

void CsvTable::add_row(const std::vector<double>& row) {
  if (row.size() != columns_.size()) {
    throw std::invalid_argument("CSV row has " + std::to_string(row.size()) + " values, header has " +
                                std::to_string(columns_.size()));
  }
  for (std::size_t c = 0; c < row.size(); ++c) data_[c].push_back(row[c]);
  row_lines_.push_back(0);
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c] == name) return data_[c];
  }
  std::string known;
  for (const auto& c : columns_) known += (known.empty() ? "" : ", ") + c;
  throw std::out_of_range("no CSV column '" + name + "' (columns: " + known + ")");
}

std::string CsvTable::to_csv() const {
  std::string out;
  for (std::size_t c = 0; c < columns_.size(); ++c) out += (c ? "," : "") + columns_[c];
  out += '\n';
  char buf[32];
  for (std::size_t r = 0; r < rows(); ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      if (c) out += ',';
      auto res = std::to_chars(buf, buf + sizeof buf, data_[c][r]);
      out.append(buf, res.ptr);
    }
    out += '\n';
  }
  return out;
}

CsvTable CsvTable::parse(const std::string& text, const std::string& source) {
  std::size_t pos = 0, line_no = 0;
  CsvTable table;
  bool have_header = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (trim(line).empty()) continue;
    auto fields = split(line);
    if (!have_header) {
      for (auto& f : fields) f = trim(f);
      table = CsvTable(fields);
      table.header_line_ = line_no;
      have_header = true;
      continue;
    }
    if (fields.size() != table.columns_.size()) {
      throw std::invalid_argument(source + ":" + std::to_string(line_no) + ": " +
                                  std::to_string(fields.size()) + " fields, header has " +
                                  std::to_string(table.columns_.size()));
    }
    std::vector<double> row;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string f = trim(fields[c]);
      double v = 0;
      auto res = std::from_chars(f.data(), f.data() + f.size(), v);
      if (f.empty() || res.ec != std::errc() || res.ptr != f.data() + f.size()) {
        throw std::invalid_argument(source + ":" + std::to_string(line_no) + ": column '" +
                                    table.columns_[c] + "': '" + f + "' is not a number");
      }
      row.push_back(v);
    }
    table.add_row(row);
    table.row_lines_.back() = line_no;
  }
  if (!have_header) throw std::invalid_argument(source + ": empty CSV, expected a header line");
  return table;
}

}  // namespace mast::fitting
