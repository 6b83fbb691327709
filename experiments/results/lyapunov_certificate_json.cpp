#include "mast/experiments/results/lyapunov_certificate_json.hpp"

#include <cmath>
#include <stdexcept>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/problems/dwell_time/power_vector.hpp"

namespace mast::experiments {
namespace {

using nlohmann::json;
using problems::JumpInequality;
using problems::LyapunovCertificate;

json matrix_json(const Eigen::MatrixXd& m, const std::string& where) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (!std::isfinite(m(i, j)))
        throw std::invalid_argument("certificate file: " + where + "[" + std::to_string(i) + "][" + std::to_string(j) +
                                    "] is " + std::to_string(m(i, j)) + ", JSON holds finite numbers only");
      row.push_back(m(i, j));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

json matrices_json(const std::vector<Eigen::MatrixXd>& ms, const std::string& where) {
  json out = json::array();
  for (std::size_t k = 0; k < ms.size(); ++k) out.push_back(matrix_json(ms[k], where + "[" + std::to_string(k) + "]"));
  return out;
}

// Reading: every accessor carries the JSON path of the value it reads, for the error message.
struct Reader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& path, const json& value, const std::string& expected) const {
    std::string shown = value.dump();
    if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
    throw InputError(file + ": " + path + ": got " + shown + ", expected " + expected);
  }

  const json& member(const json& object, const std::string& path, const std::string& key) const {
    if (!object.is_object()) fail(path, object, "an object");
    const auto it = object.find(key);
    if (it == object.end()) throw InputError(file + ": " + path + ": missing key \"" + key + "\"");
    return *it;
  }

  double number(const json& v, const std::string& path) const {
    if (!v.is_number()) fail(path, v, "a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(path, v, "a finite number");
    return x;
  }

  int integer(const json& v, const std::string& path) const {
    if (!v.is_number_integer()) fail(path, v, "an integer");
    const auto x = v.get<long long>();
    if (x < -1000000 || x > 1000000) fail(path, v, "an integer of magnitude at most 1000000");
    return static_cast<int>(x);
  }

  std::string text(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, v, "a string");
    return v.get<std::string>();
  }

  const json& array(const json& v, const std::string& path) const {
    if (!v.is_array()) fail(path, v, "an array");
    return v;
  }

  Eigen::MatrixXd matrix(const json& v, const std::string& path) const {
    array(v, path);
    const auto rows = static_cast<Eigen::Index>(v.size());
    Eigen::Index cols = 0;
    if (rows > 0) cols = static_cast<Eigen::Index>(array(v[0], path + "[0]").size());
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const std::string row_path = path + "[" + std::to_string(i) + "]";
      const json& row = array(v[static_cast<std::size_t>(i)], row_path);
      if (static_cast<Eigen::Index>(row.size()) != cols)
        fail(row_path, row, "a row of " + std::to_string(cols) + " numbers like row 0");
      for (Eigen::Index j = 0; j < cols; ++j)
        m(i, j) = number(row[static_cast<std::size_t>(j)], row_path + "[" + std::to_string(j) + "]");
    }
    return m;
  }

  std::vector<Eigen::MatrixXd> matrices(const json& v, const std::string& path) const {
    array(v, path);
    std::vector<Eigen::MatrixXd> out;
    for (std::size_t k = 0; k < v.size(); ++k) out.push_back(matrix(v[k], path + "[" + std::to_string(k) + "]"));
    return out;
  }

  LyapunovCertificate certificate(const json& c, const std::string& path) const {
    LyapunovCertificate out;
    out.method = text(member(c, path, "method"), path + ".method");
    out.half_degree = integer(member(c, path, "half_degree"), path + ".half_degree");
    if (out.half_degree < 1) fail(path + ".half_degree", c["half_degree"], "an integer >= 1");
    out.dwell_time = number(member(c, path, "dwell_time"), path + ".dwell_time");
    out.modes = matrices(member(c, path, "modes"), path + ".modes");
    if (out.modes.empty()) fail(path + ".modes", c["modes"], "at least one mode");
    const json& names = array(member(c, path, "names"), path + ".names");
    for (std::size_t k = 0; k < names.size(); ++k) out.names.push_back(text(names[k], path + ".names[" + std::to_string(k) + "]"));
    out.p = matrices(member(c, path, "p"), path + ".p");
    out.flow_slack = matrices(member(c, path, "flow_slack"), path + ".flow_slack");
    const json& jumps = array(member(c, path, "jumps"), path + ".jumps");
    for (std::size_t k = 0; k < jumps.size(); ++k) {
      const std::string jp = path + ".jumps[" + std::to_string(k) + "]";
      JumpInequality j;
      j.from = integer(member(jumps[k], jp, "from"), jp + ".from");
      j.to = integer(member(jumps[k], jp, "to"), jp + ".to");
      j.slack = matrix(member(jumps[k], jp, "slack"), jp + ".slack");
      out.jumps.push_back(std::move(j));
    }
    // The monomial order is stated so that another tool can read the file alone; here it must be
    // the order the checker computes with.
    const std::string mp = path + ".monomials";
    const json& monomials = array(member(c, path, "monomials"), mp);
    const auto n = static_cast<int>(out.modes[0].rows());
    if (n < 1) fail(path + ".modes[0]", c["modes"][0], "a non-empty square matrix");
    if (out.half_degree > 64) fail(path + ".half_degree", c["half_degree"], "an integer at most 64");
    const auto expected = problems::monomial_exponents(n, out.half_degree);
    if (monomials.size() != expected.size())
      fail(mp, monomials, std::to_string(expected.size()) + " exponent vectors (n = " + std::to_string(n) +
                              ", N = " + std::to_string(out.half_degree) + ")");
    for (std::size_t k = 0; k < expected.size(); ++k) {
      const std::string kp = mp + "[" + std::to_string(k) + "]";
      if (monomials[k] != json(expected[k])) fail(kp, monomials[k], json(expected[k]).dump() + " (lexicographic from the highest power of x_1)");
    }
    return out;
  }
};

}  // namespace

nlohmann::json lyapunov_certificates_json(const std::vector<LyapunovCertificate>& certificates) {
  json list = json::array();
  for (std::size_t k = 0; k < certificates.size(); ++k) {
    const auto& c = certificates[k];
    const std::string path = "certificates[" + std::to_string(k) + "]";
    if (c.modes.empty()) throw std::invalid_argument("certificate file: " + path + " has no mode");
    if (!std::isfinite(c.dwell_time))
      throw std::invalid_argument("certificate file: " + path + ".dwell_time is " + std::to_string(c.dwell_time) +
                                  ", JSON holds finite numbers only");
    json jumps = json::array();
    for (std::size_t i = 0; i < c.jumps.size(); ++i)
      jumps.push_back({{"from", c.jumps[i].from},
                       {"to", c.jumps[i].to},
                       {"slack", matrix_json(c.jumps[i].slack, path + ".jumps[" + std::to_string(i) + "].slack")}});
    list.push_back({{"method", c.method},
                    {"half_degree", c.half_degree},
                    {"dwell_time", c.dwell_time},
                    {"names", c.names},
                    {"monomials", problems::monomial_exponents(static_cast<int>(c.modes[0].rows()), c.half_degree)},
                    {"modes", matrices_json(c.modes, path + ".modes")},
                    {"p", matrices_json(c.p, path + ".p")},
                    {"flow_slack", matrices_json(c.flow_slack, path + ".flow_slack")},
                    {"jumps", std::move(jumps)}});
  }
  return {{"format", lyapunov_certificate_format}, {"version", lyapunov_certificate_version}, {"certificates", std::move(list)}};
}

std::vector<LyapunovCertificate> lyapunov_certificates_from_json(const nlohmann::json& j, const std::string& file) {
  const Reader r{file};
  const std::string format = r.text(r.member(j, "(top level)", "format"), "format");
  if (format != lyapunov_certificate_format) r.fail("format", j["format"], std::string("\"") + lyapunov_certificate_format + "\"");
  const int version = r.integer(r.member(j, "(top level)", "version"), "version");
  if (version != lyapunov_certificate_version)
    r.fail("version", j["version"], std::to_string(lyapunov_certificate_version) + " (the version this mast reads)");
  const json& list = r.array(r.member(j, "(top level)", "certificates"), "certificates");
  std::vector<LyapunovCertificate> out;
  for (std::size_t k = 0; k < list.size(); ++k) out.push_back(r.certificate(list[k], "certificates[" + std::to_string(k) + "]"));
  return out;
}

void write_lyapunov_certificates(const std::filesystem::path& path, const std::vector<LyapunovCertificate>& certificates) {
  write_file_atomically(path, lyapunov_certificates_json(certificates).dump(1) + "\n");
}

std::vector<LyapunovCertificate> read_lyapunov_certificates(const std::filesystem::path& path) {
  const auto text = read_file(path);
  if (!text) throw IoError("cannot read certificate file " + path.string());
  json j;
  try {
    j = json::parse(*text);
  } catch (const json::parse_error& e) {
    // e.what() locates the error as "line L, column C"; the byte offset is in e.byte.
    throw InputError(path.string() + ": not JSON: " + e.what());
  }
  return lyapunov_certificates_from_json(j, path.string());
}

}  // namespace mast::experiments
