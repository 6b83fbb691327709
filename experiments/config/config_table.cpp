#include "mast/experiments/config/config_table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>
#include "mast/common/text.hpp"

namespace mast::experiments {
namespace {

std::string position(const std::string& file, const toml::source_region& src) {
  std::ostringstream out;
  out << file << ":" << src.begin.line << ":" << src.begin.column;
  return out.str();
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

// A value on one line, whatever its size: an error message is one line. Strings have their
// line breaks escaped; arrays are written inline, the elements past the first few elided.
std::string render(const toml::node& node) {
  std::ostringstream out;
  if (auto s = node.as_string()) {
    out << '"';
    for (char c : s->get()) {
      if (c == '\n') out << "\\n";
      else if (c == '\r') out << "\\r";
      else if (c == '\t') out << "\\t";
      else out << c;
    }
    out << '"';
  } else if (node.is_table()) {
    out << "{...}";
  } else if (auto a = node.as_array()) {
    constexpr std::size_t shown = 6;
    out << "[";
    for (std::size_t i = 0; i < a->size() && i < shown; ++i) out << (i ? ", " : "") << render(*a->get(i));
    if (a->size() > shown) out << ", ... (" << a->size() << " elements)";
    out << "]";
  } else {
    node.visit([&](auto&& v) {
      if constexpr (toml::is_value<decltype(v)>) out << v;
    });
  }
  return out.str();
}

}  // namespace

ConfigTable::ConfigTable(std::shared_ptr<State> state, const toml::table* table, std::string prefix)
    : state_(std::move(state)), table_(table), prefix_(std::move(prefix)) {}

ConfigTable::~ConfigTable() = default;

ConfigTable ConfigTable::parse(const std::string& text, const std::string& source_name) {
  auto state = std::make_shared<State>();
  state->source_name = source_name;
  try {
    state->root = std::make_shared<toml::table>(toml::parse(text, source_name));
  } catch (const toml::parse_error& e) {
    throw InputError(position(source_name, e.source()) + ": invalid TOML: " +
                     std::string(e.description()));
  }
  const toml::table* root = state->root.get();
  return ConfigTable(std::move(state), root, "");
}

ConfigTable ConfigTable::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open config file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string());
}

std::string ConfigTable::path_of(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

std::string ConfigTable::where(const std::string& key) const {
  if (!key.empty()) {
    for (auto&& [k, v] : *table_) {
      if (k.str() == key) return position(state_->source_name, k.source());
    }
  }
  return position(state_->source_name, table_->source());
}

const toml::node* ConfigTable::find(const std::string& key) const {
  const toml::node* node = table_->get(key);
  if (node) state_->read.insert(node);
  return node;
}

bool ConfigTable::has(const std::string& key) const { return table_->get(key) != nullptr; }

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

const toml::node& ConfigTable::require(const std::string& key) const {
  const toml::node* node = find(key);
  if (!node) {
    // Name a misspelling in this table, with its position, rather than only the table.
    std::string hint;
    for (auto&& [k, v] : *table_) {
      const std::string name(k.str());
      if (!state_->read.count(&v) && edit_distance(name, key) <= std::max<std::size_t>(2, key.size() / 4)) {
        hint += (hint.empty() ? "; did you mean it at " : ", or at ") +
                position(state_->source_name, k.source()) + ": '" + path_of(name) + "'";
      }
    }
    throw InputError(where() + ": missing required key '" + path_of(key) + "'" +
                     (prefix_.empty() ? std::string() : " in table [" + prefix_ + "]") + hint);
  }
  return *node;
}

std::string ConfigTable::value_text(const std::string& key) const {
  const toml::node* node = table_->get(key);
  return node ? render(*node) : "<missing>";
}

void ConfigTable::fail(const std::string& key, const std::string& what) const {
  throw InputError(where(key) + ": key '" + path_of(key) + "' = " + value_text(key) + " " + what);
}

void ConfigTable::fail_element(const std::string& key, const std::vector<std::size_t>& index,
                               const std::string& what) const {
  const toml::node* node = table_->get(key);
  std::string path = path_of(key);
  for (std::size_t i : index) {
    const toml::array* a = node ? node->as_array() : nullptr;
    node = a ? a->get(i) : nullptr;
    path.append(1, '[').append(std::to_string(i)).append(1, ']');  // (a "[" + string temporary trips GCC 12 -Wrestrict)
  }
  if (!node) fail(key, what);  // no such element: the message names the whole key
  throw InputError(position(state_->source_name, node->source()) + ": key '" + path + "' = " + render(*node) +
                   " " + what);
}

double ConfigTable::to_number(const std::string& key, const toml::node& node) const {
  if (auto v = node.as_floating_point()) return v->get();
  if (auto v = node.as_integer()) return static_cast<double>(v->get());
  fail(key, "is " + type_name(node) + ", expected a number");
}

double ConfigTable::number(const std::string& key, const Range& range) const {
  const double v = to_number(key, require(key));
  if (!range.contains(v)) fail(key, "is out of range: " + range.describe());
  return v;
}

double ConfigTable::number_or(const std::string& key, double fallback, const Range& range) const {
  return has(key) ? number(key, range) : fallback;
}

long long ConfigTable::integer(const std::string& key, const Range& range) const {
  const toml::node& node = require(key);
  auto v = node.as_integer();
  if (!v) fail(key, "is " + type_name(node) + ", expected an integer");
  if (!range.contains(static_cast<double>(v->get()))) {
    fail(key, "is out of range: " + range.describe());
  }
  return v->get();
}

long long ConfigTable::integer_or(const std::string& key, long long fallback,
                                  const Range& range) const {
  return has(key) ? integer(key, range) : fallback;
}

bool ConfigTable::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const toml::node& node = require(key);
  auto v = node.as_boolean();
  if (!v) fail(key, "is " + type_name(node) + ", expected true or false");
  return v->get();
}

std::string ConfigTable::string(const std::string& key) const {
  const toml::node& node = require(key);
  auto v = node.as_string();
  if (!v) fail(key, "is " + type_name(node) + ", expected a string");
  return v->get();
}

std::string ConfigTable::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

std::string ConfigTable::choice(const std::string& key,
                                const std::vector<std::string>& allowed) const {
  std::string v = string(key);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  fail(key, "is not one of " + common::quoted_list(allowed));
}

std::string ConfigTable::choice_or(const std::string& key, const std::string& fallback,
                                   const std::vector<std::string>& allowed) const {
  return has(key) ? choice(key, allowed) : fallback;
}

std::vector<std::string> ConfigTable::strings(const std::string& key, std::size_t min_size) const {
  const toml::node& node = require(key);
  auto arr = node.as_array();
  if (!arr) fail(key, "is " + type_name(node) + ", expected an array of strings");
  if (arr->size() < min_size)
    fail(key, "has " + std::to_string(arr->size()) + " elements, expected at least " + std::to_string(min_size));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& el = *arr->get(i);
    auto str = el.as_string();
    if (!str) fail_element(key, {i}, "is " + type_name(el) + ", expected a string");
    out.push_back(str->get());
  }
  return out;
}

std::vector<double> ConfigTable::numbers(const std::string& key, const Range& range,
                                         std::size_t min_size, std::size_t max_size) const {
  const toml::node& node = require(key);
  auto arr = node.as_array();
  if (!arr) fail(key, "is " + type_name(node) + ", expected an array of numbers");
  if (arr->size() < min_size || arr->size() > max_size) {
    std::ostringstream limit;
    limit << "has " << arr->size() << " elements, expected ";
    if (min_size == max_size) limit << min_size;
    else if (max_size == static_cast<std::size_t>(-1)) limit << "at least " << min_size;
    else limit << "between " << min_size << " and " << max_size;
    fail(key, limit.str());
  }
  std::vector<double> out;
  out.reserve(arr->size());
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& el = *arr->get(i);
    double v = 0;
    if (auto f = el.as_floating_point()) v = f->get();
    else if (auto n = el.as_integer()) v = static_cast<double>(n->get());
    else fail_element(key, {i}, "is " + type_name(el) + ", expected a number");
    if (!range.contains(v)) fail_element(key, {i}, "is out of range: " + range.describe());
    out.push_back(v);
  }
  return out;
}

ConfigTable ConfigTable::table(const std::string& key) const {
  const toml::node& node = require(key);
  auto t = node.as_table();
  if (!t) fail(key, "is " + type_name(node) + ", expected a table [" + path_of(key) + "]");
  return ConfigTable(state_, t, path_of(key));
}

std::optional<ConfigTable> ConfigTable::optional_table(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return table(key);
}

std::vector<std::vector<double>> ConfigTable::matrix(const std::string& key) const {
  const toml::node& node = require(key);
  auto rows = node.as_array();
  if (!rows || rows->empty()) fail(key, "is " + type_name(node) + ", expected a matrix given by rows [[a, b], [c, d]]");
  std::vector<std::vector<double>> out;
  for (std::size_t r = 0; r < rows->size(); ++r) {
    auto row = rows->get(r)->as_array();
    if (!row || row->empty()) {
      fail_element(key, {r}, "is " + type_name(*rows->get(r)) + ", expected a non-empty array of numbers (a row)");
    }
    if (!out.empty() && row->size() != out.front().size()) {
      fail_element(key, {r}, "is a row of " + std::to_string(row->size()) + " elements, row 0 has " +
                                 std::to_string(out.front().size()) + " (a matrix needs rows of equal length)");
    }
    std::vector<double> values;
    for (std::size_t c = 0; c < row->size(); ++c) {
      const toml::node& el = *row->get(c);
      double v = 0;
      if (auto f = el.as_floating_point()) v = f->get();
      else if (auto n = el.as_integer()) v = static_cast<double>(n->get());
      else fail_element(key, {r, c}, "is " + type_name(el) + ", expected a number");
      if (!std::isfinite(v)) fail_element(key, {r, c}, "is not a finite number");
      values.push_back(v);
    }
    out.push_back(std::move(values));
  }
  return out;
}

std::vector<ConfigTable> ConfigTable::tables(const std::string& key) const {
  const toml::node& node = require(key);
  auto arr = node.as_array();
  if (!arr || !arr->is_array_of_tables()) {
    fail(key, "is " + type_name(node) + ", expected an array of tables [[" + path_of(key) + "]]");
  }
  std::vector<ConfigTable> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node* el = arr->get(i);
    state_->read.insert(el);
    out.push_back(ConfigTable(state_, el->as_table(),
                              path_of(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

void ConfigTable::check_unread(const toml::table& table, const std::string& prefix) const {
  for (auto&& [k, v] : table) {
    const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (!state_->read.count(&v)) {
      const std::string what = v.is_table() ? "unknown table [" + path + "]"
                                            : "unknown key '" + path + "' = " + render(v);
      throw InputError(position(state_->source_name, k.source()) + ": " + what +
                       " (not used by this experiment; check its spelling)");
    }
    if (auto t = v.as_table()) check_unread(*t, path);
    if (auto a = v.as_array(); a && a->is_array_of_tables()) {
      for (std::size_t i = 0; i < a->size(); ++i) {
        check_unread(*a->get(i)->as_table(), path + "[" + std::to_string(i) + "]");
      }
    }
  }
}

void ConfigTable::finish() const { check_unread(*table_, prefix_); }

}  // namespace mast::experiments
