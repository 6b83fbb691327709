#pragma once
// Two kinds of failure, kept apart as Ceres and Ruckig keep them:
//  - bad input from a caller (a config, a data file, an argument out of its range) is validated
//    where it enters and reported as std::invalid_argument naming the quantity, its value and
//    the limit it broke; the command line answers it with exit code 2, Python with ValueError;
//  - a broken invariant inside mast, or a call that breaks a documented precondition, is a
//    programmer error: MAST_ASSERT throws InternalError (file:line, the condition, a message),
//    which is not an invalid_argument, so it is never mistaken for bad input (exit code 4,
//    Python RuntimeError). The checks stay on in release builds: they are cheap, and a wrong
//    number is worse than a stopped run.
#include <stdexcept>
#include <string>

namespace mast::common {

class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void internal_error(const char* file, int line, const char* condition, const std::string& what);

}  // namespace mast::common

#define MAST_ASSERT(condition, what)                                                   \
  do {                                                                                 \
    if (!(condition)) ::mast::common::internal_error(__FILE__, __LINE__, #condition, (what)); \
  } while (false)

/// For a place no valid state reaches (after every case has returned).
#define MAST_UNREACHABLE(what) ::mast::common::internal_error(__FILE__, __LINE__, "unreachable", (what))
