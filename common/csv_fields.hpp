#pragma once
// The CSV tokenizer every reader shares: the line loop with 1-based line numbers, fields split
// at commas (with RFC 4180 quoting, so a text field may hold a comma) or at white space, strict
// numbers, and the header that maps column names to indices. Messages name source and line.
#include <cstddef>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace mast::common {

/// Calls fn(line, line_no) for every line of text, blank ones included; line numbers are
/// 1-based, and the '\n' and a trailing '\r' (CRLF files) are removed.
template <class Fn>
void for_each_line(std::string_view text, Fn&& fn) {
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    fn(line, ++line_no);
  }
}

/// for_each_line over a stream read in chunks of `chunk` bytes, so a file larger than memory
/// can be read: the same lines, line numbers and '\r' removal as for_each_line of its text.
template <class Fn>
void for_each_stream_line(std::istream& in, Fn&& fn, std::size_t chunk = std::size_t{1} << 20) {
  std::string buffer;
  std::string block(chunk, '\0');
  std::size_t done = 0;  // lines handed to fn so far
  const auto lines = [&](std::string_view text) {
    std::size_t last = 0;
    for_each_line(text, [&](std::string_view line, std::size_t k) {
      last = k;
      fn(line, done + k);
    });
    done += last;
  };
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    buffer.append(block.data(), static_cast<std::size_t>(in.gcount()));
    const std::size_t end = buffer.rfind('\n');
    if (end == std::string::npos) continue;
    lines(std::string_view(buffer).substr(0, end + 1));
    buffer.erase(0, end + 1);
  }
  if (!buffer.empty()) lines(buffer);
}

/// The text without leading and trailing spaces, tabs and '\r'.
std::string_view trim(std::string_view s);
inline bool is_blank(std::string_view line) { return trim(line).empty(); }

/// The fields of one comma-separated line, each trimmed. A field may be quoted ("a, b"; a
/// doubled quote "" inside stands for one quote); white space around the quotes is dropped.
/// Throws std::invalid_argument "source:line:column: ..." for an unterminated quote or text
/// after a closing quote.
std::vector<std::string> split_csv(std::string_view line, std::string_view source, std::size_t line_no);

/// The fields of a line separated by runs of spaces and tabs (no empty fields).
std::vector<std::string> split_whitespace(std::string_view line);

/// Reads the whole field as a number (std::from_chars: no sign '+', no trailing text); false
/// when it is empty or not a number.
bool parse_number(std::string_view field, double& value);

/// The field as written to a CSV file: quoted when it holds a comma, a quote, a line break or
/// white space at either end, so that split_csv reads it back unchanged.
std::string csv_quote(std::string_view field);

/// "column 'x' appears twice (fields i and j)" for the first name given twice; empty when the
/// names are distinct. Callers prefix the place ("source:line: ").
std::string duplicate_column(const std::vector<std::string>& names);

/// "missing required column 'x' (header: ...; required: ...)", for a header that lacks `name`.
std::string missing_column(std::string_view name, const std::vector<std::string>& header,
                           const std::vector<std::string>& required);

/// A header line: the column names and where they are.
class CsvHeader {
 public:
  CsvHeader() = default;
  /// A UTF-8 byte order mark before the first name is dropped. Throws std::invalid_argument
  /// "source:line: column 'x' appears twice (fields i and j)".
  CsvHeader(std::vector<std::string> names, std::string source, std::size_t line);

  const std::vector<std::string>& names() const { return names_; }
  std::size_t size() const { return names_.size(); }
  std::size_t line() const { return line_; }
  /// The index of `name`, or std::string::npos when there is no such column.
  std::size_t find(std::string_view name) const;
  /// The index of `name`; throws std::invalid_argument "source:line: missing required column
  /// 'name' (header: ...; required: ...)" naming the schema's `required` columns.
  std::size_t require(std::string_view name, const std::vector<std::string>& required) const;

 private:
  std::vector<std::string> names_;
  std::string source_;
  std::size_t line_ = 0;
};

}  // namespace mast::common
