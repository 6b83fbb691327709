#pragma once
// Errors in user input (configs and command-line flags). The CLI maps them to exit code 2.
#include <stdexcept>
#include <string>

namespace mast::experiments {

/// A config or argument that is malformed, unknown, of the wrong type or out of range.
/// The message already names the file, line, column, key, value and limit.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mast::experiments
