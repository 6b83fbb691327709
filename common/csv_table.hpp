#pragma once
// A table with named columns: how mast writes time series and result tables, and reads data
// back. Columns hold numbers, written with round-trip precision, or text (a parameter's name, a
// vehicle's class, an agent's role), quoted when needed. Parsing names the source, line and
// column of any fault.
#include <cstddef>
#include <string>
#include <variant>
#include <vector>

namespace mast::common {

class CsvTable {
 public:
  /// One cell of a row: a number, or text in a text column.
  using Cell = std::variant<double, std::string>;

  CsvTable() = default;
  /// Every column numeric.
  explicit CsvTable(std::vector<std::string> columns);
  /// The columns named in `text_columns` hold text. Throws std::invalid_argument for a column
  /// name given twice, std::out_of_range for a text column that is not a column.
  CsvTable(std::vector<std::string> columns, const std::vector<std::string>& text_columns);

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return row_lines_.size(); }
  bool is_text(const std::string& name) const { return is_text_[index(name)]; }
  /// The index of a column, or std::string::npos when there is none of that name.
  std::size_t find(const std::string& name) const;
  /// Throws std::invalid_argument "source:line: missing required column 'x' (header: ...;
  /// required: ...)", blaming the header line, for the first of `required` that is absent.
  void require_columns(const std::vector<std::string>& required, const std::string& source) const;

  /// Appends one row of numbers; throws std::invalid_argument if its width differs from the
  /// header or the table has text columns.
  void add_row(const std::vector<double>& row);
  /// Appends one row of cells; each cell's kind must be its column's.
  void add_cells(const std::vector<Cell>& row);
  /// A numeric column by name; throws std::out_of_range naming the column and the ones that
  /// exist, std::invalid_argument for a text column.
  const std::vector<double>& column(const std::string& name) const;
  /// A text column by name; the same errors the other way round.
  const std::vector<std::string>& text_column(const std::string& name) const;
  double at(std::size_t row, const std::string& name) const { return column(name).at(row); }
  /// 1-based line of the header in the text given to parse(); 0 for a table built in memory.
  std::size_t header_line() const { return header_line_; }
  /// 1-based line that row `row` came from in parse() (blank lines are skipped, so it is not
  /// always row + 2); 0 for rows added in memory. Throws std::out_of_range past the last row.
  std::size_t source_line(std::size_t row) const { return row_lines_.at(row); }

  /// Header line, then rows; numbers in the shortest form that reads back to the same double,
  /// text quoted where a comma, quote or edge space needs it.
  std::string to_csv() const;
  /// Parses text written by to_csv() or any comma-separated file with a header line, whose
  /// columns are numeric except those named in `text_columns` (absent ones are ignored).
  /// `source` names the file in messages ("file:line: ...").
  static CsvTable parse(const std::string& text, const std::string& source,
                        const std::vector<std::string>& text_columns = {});

 private:
  std::size_t index(const std::string& name) const;
  void check_width(std::size_t values) const;  // throws std::invalid_argument

  std::vector<std::string> columns_;
  std::vector<bool> is_text_;
  std::vector<std::vector<double>> numbers_;    // column-major; empty for a text column
  std::vector<std::vector<std::string>> text_;  // column-major; empty for a numeric column
  std::size_t header_line_ = 0;
  std::vector<std::size_t> row_lines_;          // source line per row, 0 if not parsed
};

}  // namespace mast::common
