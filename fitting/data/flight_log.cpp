#include "mast/fitting/data/flight_log.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include "mast/common/text.hpp"

namespace mast::fitting {
FlightLog flight_log_from_table(const common::CsvTable& table, const std::string& source) {
  const std::size_t n = table.rows();
  std::array<const std::vector<double>*, kFlightLogColumns.size()> col{};
  table.require_columns(std::vector<std::string>(kFlightLogColumns.begin(), kFlightLogColumns.end()), source);
  for (std::size_t k = 0; k < col.size(); ++k) col[k] = &table.column(kFlightLogColumns[k]);
  const std::size_t last_line = n ? table.source_line(n - 1) : table.header_line();
  if (n < kFlightLogMinSamples) {
    throw std::invalid_argument(common::at_line(source, last_line) + "flight log ends with " +
                                std::to_string(n) + " samples; at least " +
                                std::to_string(kFlightLogMinSamples) +
                                " are needed to estimate an acceleration");
  }

  FlightLog log;
  log.source = source;
  Eigen::VectorXd* out[] = {&log.t, &log.x, &log.y, &log.pitch_cmd, &log.roll_cmd};
  for (auto* v : out) v->resize(static_cast<Eigen::Index>(n));
  log.line.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t line = table.source_line(r);
    log.line[r] = line;
    for (std::size_t k = 0; k < col.size(); ++k) {
      const double v = (*col[k])[r];
      const std::string name = kFlightLogColumns[k];
      if (!std::isfinite(v)) {
        throw std::invalid_argument(common::at_line(source, line) + "column '" + name + "': value " + common::shortest(v) +
                                    " is not finite");
      }
      const bool attitude = k >= 3;  // pitch_cmd, roll_cmd
      if (attitude && std::abs(v) > kFlightLogMaxAttitude) {
        throw std::invalid_argument(common::at_line(source, line) + "column '" + name + "': " + common::shortest(v) +
                                    " rad is beyond the limit +-pi/2 rad (degrees given for "
                                    "radians?)");
      }
      (*out[k])(static_cast<Eigen::Index>(r)) = v;
    }
    if (r > 0 && !(log.t(r) > log.t(r - 1))) {
      throw std::invalid_argument(common::at_line(source, line) + "column 't': " + common::shortest(log.t(r)) +
                                  " s is not after " + common::shortest(log.t(r - 1)) + " s on line " +
                                  std::to_string(log.line[r - 1]) +
                                  "; time must be strictly increasing");
    }
  }
  return log;
}

FlightLog parse_flight_log(const std::string& text, const std::string& source) {
  return flight_log_from_table(common::CsvTable::parse(text, source), source);
}

FlightLog read_flight_log(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open flight log");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_flight_log(text.str(), file.string());
}

common::CsvTable to_table(const FlightLog& log) {
  const Eigen::VectorXd* cols[] = {&log.t, &log.x, &log.y, &log.pitch_cmd, &log.roll_cmd};
  for (std::size_t k = 1; k < kFlightLogColumns.size(); ++k) {
    if (cols[k]->size() != log.t.size()) {
      throw std::invalid_argument("flight log " + log.source + ": column '" + kFlightLogColumns[k] +
                                  "' has " + std::to_string(cols[k]->size()) +
                                  " samples, 't' has " + std::to_string(log.t.size()));
    }
  }
  common::CsvTable table(std::vector<std::string>(kFlightLogColumns.begin(), kFlightLogColumns.end()));
  for (Eigen::Index r = 0; r < log.t.size(); ++r) {
    table.add_row({log.t(r), log.x(r), log.y(r), log.pitch_cmd(r), log.roll_cmd(r)});
  }
  return table;
}

}  // namespace mast::fitting
