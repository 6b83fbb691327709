#pragma once
// One data row of a headed CSV file as the field readers see it: a field by column index, read
// as a finite number or an integer, and failures as "source:LINE: column 'Name': what" (the
// name as the file's header spells it). Used by the NGSIM and highD readers.
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "mast/common/csv_fields.hpp"
#include "mast/common/text.hpp"

namespace mast::fitting {

class RowFields {
 public:
  RowFields(const std::vector<std::string>& fields, const std::vector<std::string>& names,
            const std::string& source, std::size_t line)
      : fields_(fields), names_(names), source_(source), line_(line) {}

  const std::string& text(std::size_t c) const { return fields_[c]; }
  std::size_t line() const { return line_; }

  double number(std::size_t c) const {
    const std::string& s = fields_[c];
    if (s.empty()) fail(c, "is empty");
    double v = 0;
    if (!common::parse_number(s, v)) fail(c, "'" + s + "' is not a number");
    if (!std::isfinite(v)) fail(c, "value " + s + " is not finite");
    return v;
  }

  long long integer(std::size_t c, long long min_value) const {
    const double v = number(c);
    if (v != std::floor(v) || v < static_cast<double>(min_value) ||
        v > static_cast<double>(std::numeric_limits<int>::max())) {
      fail(c, common::shortest(v) + " is not an integer >= " + std::to_string(min_value));
    }
    return static_cast<long long>(v);
  }

  double positive(std::size_t c, const char* unit) const {
    const double v = number(c);
    if (!(v > 0)) fail(c, common::shortest(v) + " " + unit + " is not > 0");
    return v;
  }

  [[noreturn]] void fail(std::size_t c, const std::string& what) const {
    throw std::invalid_argument(common::at_line(source_, line_) + "column '" + names_[c] + "': " + what);
  }

 private:
  const std::vector<std::string>& fields_;
  const std::vector<std::string>& names_;
  const std::string& source_;
  std::size_t line_;
};

}  // namespace mast::fitting
