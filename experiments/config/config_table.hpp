#pragma once
// Strict reading of TOML experiment configs. Every read names its key; every failure names the
// file, line, column, key, value and the limit it broke; keys nobody read are rejected by
// finish(), so a typo in a config never silently falls back to a default.
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/config/range.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace mast::experiments {

class ConfigTable {
 public:
  /// Parses a file. Syntax errors become InputError with file:line:column.
  static ConfigTable load(const std::filesystem::path& file);
  /// Parses text; `source_name` stands for the file in messages.
  static ConfigTable parse(const std::string& text, const std::string& source_name);

  ConfigTable(const ConfigTable&) = default;
  ConfigTable& operator=(const ConfigTable&) = default;
  ~ConfigTable();

  bool has(const std::string& key) const;

  double number(const std::string& key, const Range& range) const;
  double number_or(const std::string& key, double fallback, const Range& range) const;
  long long integer(const std::string& key, const Range& range) const;
  long long integer_or(const std::string& key, long long fallback, const Range& range) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `allowed`.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& allowed) const;
  /// An array of numbers, each in `range`, with min_size <= length <= max_size.
  std::vector<double> numbers(const std::string& key, const Range& range, std::size_t min_size = 0,
                              std::size_t max_size = static_cast<std::size_t>(-1)) const;

  /// An array of strings with at least min_size elements.
  std::vector<std::string> strings(const std::string& key, std::size_t min_size = 0) const;

  /// A rectangular matrix given by rows, [[a, b], [c, d]]: every row an array of numbers of the
  /// same length (>= 1), every element finite. The message of a failure names the row.
  std::vector<std::vector<double>> matrix(const std::string& key) const;

  ConfigTable table(const std::string& key) const;
  std::optional<ConfigTable> optional_table(const std::string& key) const;
  std::vector<ConfigTable> tables(const std::string& key) const;  // [[array.of.tables]]

  /// Throws InputError for the first key (in document order) that no accessor read.
  void finish() const;

  /// "file:line:column" of a key of this table (or of the table itself when key is empty).
  std::string where(const std::string& key = {}) const;
  /// Dotted path of a key in this table, e.g. "grid.spacing".
  std::string path_of(const std::string& key) const;
  const std::string& source_name() const { return state_->source_name; }

  /// Throws InputError "<file:line:col>: key '<path>' = <value> <what>", on one line (a long
  /// array is shortened).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// The same for one element of an array value, at the element's own position:
  /// "<file:line:col>: key 'grid.kx[3]' = -1 <what>"; index {r, c} names an element of a row.
  [[noreturn]] void fail_element(const std::string& key, const std::vector<std::size_t>& index,
                                 const std::string& what) const;

 private:
  struct State {
    std::string source_name;
    std::shared_ptr<toml::table> root;
    std::set<const toml::node*> read;
  };
  ConfigTable(std::shared_ptr<State> state, const toml::table* table, std::string prefix);

  const toml::node* find(const std::string& key) const;
  const toml::node& require(const std::string& key) const;
  double to_number(const std::string& key, const toml::node& node) const;
  std::string value_text(const std::string& key) const;
  void check_unread(const toml::table& table, const std::string& prefix) const;

  std::shared_ptr<State> state_;
  const toml::table* table_;
  std::string prefix_;
};

}  // namespace mast::experiments
