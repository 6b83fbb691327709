#pragma once
// A config with some keys replaced: a sweep point's, or `mast run CONFIG --set KEY=VALUE`.
// Keys are dotted paths through tables, with [i] for an element of an array (of tables or of
// values): "network.damping_per_s", "scenario[2].agents", "exchange.rates_hz[0]".
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace mast::experiments {

/// The base TOML text with each (key, value) set; values are JSON numbers, booleans, strings or
/// arrays of them. A number replacing an integer stays an integer when it is integral. The
/// parent of every key must exist; the key itself may be new (an optional key of the kind).
/// Throws InputError naming `source`, the key and what is missing.
std::string override_toml(const std::string& text, const std::string& source,
                          const std::vector<std::pair<std::string, nlohmann::json>>& values);

/// One "KEY=VALUE" of `mast run --set`: VALUE is read as JSON when it parses (numbers, true,
/// false, arrays, quoted strings) and as a plain string otherwise. Throws InputError naming the
/// argument when there is no '=' or the key is empty.
std::pair<std::string, nlohmann::json> parse_key_value(const std::string& argument);

}  // namespace mast::experiments
