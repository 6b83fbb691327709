#include "mast/fitting/data/flight_log.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mast::fitting {
namespace {

// Shortest form that reads back to v, as the file would have it.
std::string num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string where(const std::string& source, std::size_t line) {
  return source + ":" + std::to_string(line) + ": ";
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Throws unless exactly one column is called `name`; the header line is the place to blame.
void required_column(const CsvTable& table, const std::string& name, const std::string& source) {
  const auto& cols = table.columns();
  std::size_t found = cols.size();
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (cols[c] != name) continue;
    if (found != cols.size()) {
      throw std::invalid_argument(where(source, table.header_line()) + "column '" + name +
                                  "' appears twice (fields " + std::to_string(found + 1) + " and " +
                                  std::to_string(c + 1) + ")");
    }
    found = c;
  }
  if (found == cols.size()) {
    std::vector<std::string> need(kFlightLogColumns.begin(), kFlightLogColumns.end());
    throw std::invalid_argument(where(source, table.header_line()) + "missing required column '" +
                                name + "' (header: " + joined(cols) +
                                "; required: " + joined(need) + ")");
  }
}

}  // namespace

FlightLog flight_log_from_table(const CsvTable& table, const std::string& source) {
  const std::size_t n = table.rows();
  std::array<const std::vector<double>*, kFlightLogColumns.size()> col{};
  for (std::size_t k = 0; k < col.size(); ++k) {
    required_column(table, kFlightLogColumns[k], source);
    col[k] = &table.column(kFlightLogColumns[k]);
  }
  const std::size_t last_line = n ? table.source_line(n - 1) : table.header_line();
  if (n < kFlightLogMinSamples) {
    throw std::invalid_argument(where(source, last_line) + "flight log ends with " +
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
        throw std::invalid_argument(where(source, line) + "column '" + name + "': value " + num(v) +
                                    " is not finite");
      }
      const bool attitude = k >= 3;  // pitch_cmd, roll_cmd
      if (attitude && std::abs(v) > kFlightLogMaxAttitude) {
        throw std::invalid_argument(where(source, line) + "column '" + name + "': " + num(v) +
                                    " rad is beyond the limit +-pi/2 rad (degrees given for "
                                    "radians?)");
      }
      (*out[k])(static_cast<Eigen::Index>(r)) = v;
    }
    if (r > 0 && !(log.t(r) > log.t(r - 1))) {
      throw std::invalid_argument(where(source, line) + "column 't': " + num(log.t(r)) +
                                  " s is not after " + num(log.t(r - 1)) + " s on line " +
                                  std::to_string(log.line[r - 1]) +
                                  "; time must be strictly increasing");
    }
  }
  return log;
}

FlightLog parse_flight_log(const std::string& text, const std::string& source) {
  return flight_log_from_table(CsvTable::parse(text, source), source);
}

FlightLog read_flight_log(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open flight log");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_flight_log(text.str(), file.string());
}

CsvTable to_table(const FlightLog& log) {
  const Eigen::VectorXd* cols[] = {&log.t, &log.x, &log.y, &log.pitch_cmd, &log.roll_cmd};
  for (std::size_t k = 1; k < kFlightLogColumns.size(); ++k) {
    if (cols[k]->size() != log.t.size()) {
      throw std::invalid_argument("flight log " + log.source + ": column '" + kFlightLogColumns[k] +
                                  "' has " + std::to_string(cols[k]->size()) +
                                  " samples, 't' has " + std::to_string(log.t.size()));
    }
  }
  CsvTable table(std::vector<std::string>(kFlightLogColumns.begin(), kFlightLogColumns.end()));
  for (Eigen::Index r = 0; r < log.t.size(); ++r) {
    table.add_row({log.t(r), log.x(r), log.y(r), log.pitch_cmd(r), log.roll_cmd(r)});
  }
  return table;
}

}  // namespace mast::fitting
