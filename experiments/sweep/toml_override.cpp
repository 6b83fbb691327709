#include "mast/experiments/sweep/toml_override.hpp"

#include <cmath>
#include <sstream>
#include <toml++/toml.h>

#include "mast/experiments/config/config_error.hpp"

namespace mast::experiments {
namespace {

struct Segment {
  std::string name;
  std::vector<std::size_t> indices;  // "a[1][0]"
};

std::vector<Segment> split_key(const std::string& key, const std::string& source) {
  std::vector<Segment> out;
  std::size_t i = 0;
  while (i <= key.size()) {
    Segment s;
    while (i < key.size() && key[i] != '.' && key[i] != '[') s.name += key[i++];
    while (i < key.size() && key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos) throw InputError(source + ": key '" + key + "' has an unclosed '['");
      const std::string digits = key.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
        throw InputError(source + ": key '" + key + "': '[" + digits + "]' is not an index");
      s.indices.push_back(std::stoul(digits));
      i = close + 1;
    }
    if (s.name.empty()) throw InputError(source + ": key '" + key + "' has an empty part");
    out.push_back(std::move(s));
    if (i == key.size()) break;
    if (key[i] != '.') throw InputError(source + ": key '" + key + "': expected '.' after ']'");
    ++i;
  }
  return out;
}

// Calls f with the concrete TOML value held by `n` (toml++ inserts concrete types).
template <class F>
void with_concrete(toml::node& n, F&& f) {
  if (auto* a = n.as_array()) f(std::move(*a));
  else if (auto* i = n.as_integer()) f(i->get());
  else if (auto* d = n.as_floating_point()) f(d->get());
  else if (auto* b = n.as_boolean()) f(b->get());
  else f(std::string(n.as_string()->get()));
}

// A TOML node for a JSON value; `like` (the node replaced, or null) keeps integers integers.
std::unique_ptr<toml::node> to_toml(const nlohmann::json& v, const toml::node* like, const std::string& key) {
  if (v.is_boolean()) return std::make_unique<toml::value<bool>>(v.get<bool>());
  if (v.is_string()) return std::make_unique<toml::value<std::string>>(v.get<std::string>());
  if (v.is_number_integer()) return std::make_unique<toml::value<int64_t>>(v.get<int64_t>());
  if (v.is_number()) {
    const double d = v.get<double>();
    if (like && like->is_integer() && std::floor(d) == d && std::abs(d) < 9e15)
      return std::make_unique<toml::value<int64_t>>(static_cast<int64_t>(d));
    return std::make_unique<toml::value<double>>(d);
  }
  if (v.is_array()) {
    auto arr = std::make_unique<toml::array>();
    const toml::array* old = like ? like->as_array() : nullptr;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const toml::node* el = old && k < old->size() ? old->get(k) : nullptr;
      auto n = to_toml(v[k], el, key);
      with_concrete(*n, [&](auto&& x) { arr->push_back(std::move(x)); });
    }
    return arr;
  }
  throw InputError("key '" + key + "': value " + v.dump() + " is not a number, boolean, string or array");
}

}  // namespace

std::string override_toml(const std::string& text, const std::string& source,
                          const std::vector<std::pair<std::string, nlohmann::json>>& values) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw InputError(m.str());
  }
  for (const auto& [key, value] : values) {
    const auto path = split_key(key, source);
    toml::table* table = &root;
    for (std::size_t p = 0; p < path.size(); ++p) {
      const Segment& s = path[p];
      const bool last = p + 1 == path.size();
      toml::node* node = table->get(s.name);
      if (!node && !(last && s.indices.empty()))
        throw InputError(source + ": key '" + key + "': the base config has no '" + s.name + "'");
      if (last && s.indices.empty()) {
        auto fresh = to_toml(value, node, key);
        with_concrete(*fresh, [&](auto&& v) { table->insert_or_assign(s.name, std::move(v)); });
        break;
      }
      for (std::size_t q = 0; q < s.indices.size(); ++q) {
        toml::array* arr = node->as_array();
        if (!arr || s.indices[q] >= arr->size())
          throw InputError(source + ": key '" + key + "': '" + s.name + "' has no element " +
                           std::to_string(s.indices[q]));
        toml::node* el = arr->get(s.indices[q]);
        if (last && q + 1 == s.indices.size()) {
          auto fresh = to_toml(value, el, key);
          const auto at = arr->cbegin() + static_cast<std::ptrdiff_t>(s.indices[q]);
          with_concrete(*fresh, [&](auto&& v) { arr->replace(at, std::move(v)); });
          el = nullptr;
        }
        node = el;
      }
      if (last) break;
      table = node ? node->as_table() : nullptr;
      if (!table) throw InputError(source + ": key '" + key + "': '" + s.name + "' is not a table");
    }
  }
  std::ostringstream out;
  out << toml::toml_formatter{root};
  return out.str() + "\n";
}

std::pair<std::string, nlohmann::json> parse_key_value(const std::string& argument) {
  const auto eq = argument.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set '" + argument + "': expected KEY=VALUE, e.g. network.damping_per_s=0.5");
  }
  const std::string key = argument.substr(0, eq), text = argument.substr(eq + 1);
  nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
  if (value.is_discarded() || value.is_object() || value.is_null()) value = text;  // a plain string
  return {key, value};
}

}  // namespace mast::experiments
