#include "mast/common/csv_table.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "mast/common/csv_fields.hpp"
#include "mast/common/text.hpp"

namespace mast::common {

CsvTable::CsvTable(std::vector<std::string> columns) : CsvTable(std::move(columns), {}) {}

CsvTable::CsvTable(std::vector<std::string> columns, const std::vector<std::string>& text_columns)
    : columns_(std::move(columns)),
      is_text_(columns_.size(), false),
      numbers_(columns_.size()),
      text_(columns_.size()) {
  if (const std::string twice = duplicate_column(columns_); !twice.empty()) throw std::invalid_argument(twice);
  for (const auto& t : text_columns) is_text_[index(t)] = true;
}

std::size_t CsvTable::find(const std::string& name) const {
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  return it == columns_.end() ? std::string::npos : static_cast<std::size_t>(it - columns_.begin());
}

void CsvTable::require_columns(const std::vector<std::string>& required, const std::string& source) const {
  for (const auto& name : required) {
    if (find(name) == std::string::npos)
      throw std::invalid_argument(at_line(source, header_line_) + missing_column(name, columns_, required));
  }
}

std::size_t CsvTable::index(const std::string& name) const {
  const std::size_t c = find(name);
  if (c == std::string::npos) throw std::out_of_range("no CSV column '" + name + "' (columns: " + join(columns_) + ")");
  return c;
}

void CsvTable::check_width(std::size_t values) const {
  if (values != columns_.size())
    throw std::invalid_argument("CSV row has " + std::to_string(values) + " values, header has " +
                                std::to_string(columns_.size()));
}

void CsvTable::add_row(const std::vector<double>& row) {
  check_width(row.size());
  for (std::size_t c = 0; c < row.size(); ++c) {
    if (is_text_[c]) throw std::invalid_argument("CSV column '" + columns_[c] + "' holds text, not a number");
  }
  for (std::size_t c = 0; c < row.size(); ++c) numbers_[c].push_back(row[c]);
  row_lines_.push_back(0);
}

void CsvTable::add_cells(const std::vector<Cell>& row) {
  check_width(row.size());
  for (std::size_t c = 0; c < row.size(); ++c) {
    if (is_text_[c] != std::holds_alternative<std::string>(row[c]))
      throw std::invalid_argument("CSV column '" + columns_[c] + "' holds " + (is_text_[c] ? "text" : "numbers") +
                                  ", the row gives " + (is_text_[c] ? "a number" : "text"));
  }
  for (std::size_t c = 0; c < row.size(); ++c) {
    if (is_text_[c]) text_[c].push_back(std::get<std::string>(row[c]));
    else numbers_[c].push_back(std::get<double>(row[c]));
  }
  row_lines_.push_back(0);
}

const std::vector<double>& CsvTable::column(const std::string& name) const {
  const std::size_t c = index(name);
  if (is_text_[c]) throw std::invalid_argument("CSV column '" + name + "' holds text, not numbers");
  return numbers_[c];
}

const std::vector<std::string>& CsvTable::text_column(const std::string& name) const {
  const std::size_t c = index(name);
  if (!is_text_[c]) throw std::invalid_argument("CSV column '" + name + "' holds numbers, not text");
  return text_[c];
}

std::string CsvTable::to_csv() const {
  std::string out;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (c) out += ',';
    out += csv_quote(columns_[c]);
  }
  out += '\n';
  char buf[32];
  for (std::size_t r = 0; r < rows(); ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      if (c) out += ',';
      if (is_text_[c]) {
        out += csv_quote(text_[c][r]);
      } else {
        const auto res = std::to_chars(buf, buf + sizeof buf, numbers_[c][r]);
        out.append(buf, res.ptr);
      }
    }
    out += '\n';
  }
  return out;
}

CsvTable CsvTable::parse(const std::string& text, const std::string& source,
                         const std::vector<std::string>& text_columns) {
  CsvTable table;
  bool have_header = false;
  for_each_line(text, [&](std::string_view line, std::size_t line_no) {
    if (is_blank(line)) return;
    auto fields = split_csv(line, source, line_no);
    if (!have_header) {
      const CsvHeader header(std::move(fields), source, line_no);  // rejects duplicate names
      std::vector<std::string> texts;
      for (const auto& t : text_columns)
        if (header.find(t) != std::string::npos) texts.push_back(t);
      table = CsvTable(header.names(), texts);
      table.header_line_ = line_no;
      have_header = true;
      return;
    }
    if (fields.size() != table.columns_.size()) {
      throw std::invalid_argument(at_line(source, line_no) + std::to_string(fields.size()) + " fields, header has " +
                                  std::to_string(table.columns_.size()));
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (table.is_text_[c]) {
        table.text_[c].push_back(std::move(fields[c]));
        continue;
      }
      double v = 0;
      if (!parse_number(fields[c], v)) {
        throw std::invalid_argument(at_line(source, line_no) + "column '" + table.columns_[c] + "': '" + fields[c] +
                                    "' is not a number");
      }
      table.numbers_[c].push_back(v);
    }
    table.row_lines_.push_back(line_no);
  });
  if (!have_header) throw std::invalid_argument(source + ": empty CSV, expected a header line");
  return table;
}

}  // namespace mast::common
