#include "mast/experiments/cli/exit_status.hpp"

#include <cctype>
#include <iostream>

namespace mast::experiments {
namespace {

// The digits of `s` from `pos` up to the next ':' (npos when there are none or no ':' follows).
std::size_t number_end(const std::string& s, std::size_t pos) {
  std::size_t end = pos;
  while (end < s.size() && std::isdigit(static_cast<unsigned char>(s[end]))) ++end;
  return end > pos && end < s.size() && s[end] == ':' ? end : std::string::npos;
}

}  // namespace

nlohmann::json error_json(const std::string& message, int exit_code) {
  nlohmann::json e = {{"message", message}, {"exit_code", exit_code}, {"file", nullptr}, {"line", nullptr},
                      {"column", nullptr}};
  // "file:12:7: ..." or "file:12: ...": the first ':' followed by a number that ends in ':'.
  for (std::size_t colon = message.find(':'); colon != std::string::npos; colon = message.find(':', colon + 1)) {
    const std::size_t line_end = number_end(message, colon + 1);
    if (line_end == std::string::npos || colon == 0) continue;
    e["file"] = message.substr(0, colon);
    e["line"] = std::stoi(message.substr(colon + 1, line_end - colon - 1));
    const std::size_t column_end = number_end(message, line_end + 1);
    if (column_end != std::string::npos) e["column"] = std::stoi(message.substr(line_end + 1, column_end - line_end - 1));
    break;
  }
  return {{"error", e}};
}

int report_error(bool json, int exit_code, const std::string& message) {
  if (json) {
    std::cout << error_json(message, exit_code).dump() << "\n";
  } else {
    std::cerr << "mast: " << message << "\n";
  }
  return exit_code;
}

}  // namespace mast::experiments
