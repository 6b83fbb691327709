#pragma once
// A numeric table with named columns: how mast writes time series and reads data back.
// Written with round-trip precision; parsing names the source, line and column of any fault.
#include <string>
#include <vector>

namespace mast::fitting {

class CsvTable {
 public:
  CsvTable() = default;
  explicit CsvTable(std::vector<std::string> columns);

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return data_.empty() ? 0 : data_.front().size(); }

  /// Appends one row; throws std::invalid_argument if its width differs from the header.
  void add_row(const std::vector<double>& row);
  /// Column by name; throws std::out_of_range naming the column and the ones that exist.
  const std::vector<double>& column(const std::string& name) const;
  double at(std::size_t row, const std::string& name) const { return column(name).at(row); }
  /// 1-based line of the header in the text given to parse(); 0 for a table built in memory.
  std::size_t header_line() const { return header_line_; }
  /// 1-based line that row `row` came from in parse() (blank lines are skipped, so it is not
  /// always row + 2); 0 for rows added by add_row. Throws std::out_of_range past the last row.
  std::size_t source_line(std::size_t row) const { return row_lines_.at(row); }

  /// Header line, then rows; numbers in the shortest form that reads back to the same double.
  std::string to_csv() const;
  /// Parses text written by to_csv() or any comma-separated numeric file with a header line.
  /// `source` names the file in messages ("file:line: ...").
  static CsvTable parse(const std::string& text, const std::string& source);

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> data_;  // column-major
  std::size_t header_line_ = 0;
  std::vector<std::size_t> row_lines_;     // source line per row, 0 if not parsed
};

}  // namespace mast::fitting
