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

  /// Header line, then rows; numbers in the shortest form that reads back to the same double.
  std::string to_csv() const;
  /// Parses text written by to_csv() or any comma-separated numeric file with a header line.
  /// `source` names the file in messages ("file:line: ...").
  static CsvTable parse(const std::string& text, const std::string& source);

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> data_;  // column-major
};

}  // namespace mast::fitting
