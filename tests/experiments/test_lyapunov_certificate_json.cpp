// The certificate file: every double survives writing and reading bit for bit, and malformed
// files are rejected with the file, the JSON path, the value and what was expected.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/lyapunov_certificate_json.hpp"

namespace fs = std::filesystem;
namespace ex = mast::experiments;
namespace mp = mast::problems;

namespace {

// Doubles of every kind: random bit patterns (all exponents), subnormals, extremes, and the
// decimal-looking values a solver produces.
double awkward_double(std::mt19937_64& rng, int k) {
  switch (k % 6) {
    case 0: {
      double x;
      do x = std::bit_cast<double>(rng());
      while (!std::isfinite(x));
      return x;
    }
    case 1: return std::ldexp(static_cast<double>(rng() % 1000 + 1), -1074 + static_cast<int>(rng() % 40));
    case 2: return (k % 4 == 0 ? -1 : 1) * std::numeric_limits<double>::max();
    case 3: return 0.1 * static_cast<double>(k) + 1e-17;
    case 4: return std::nextafter(1.0, 2.0);
    default: return std::uniform_real_distribution<double>(-1, 1)(rng);
  }
}

Eigen::MatrixXd awkward_matrix(int rows, int cols, std::mt19937_64& rng, int& k) {
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = awkward_double(rng, k++);
  return m;
}

mp::LyapunovCertificate sample(std::mt19937_64& rng, int half_degree) {
  int k = 0;
  mp::LyapunovCertificate c;
  c.method = half_degree == 1 ? "geromel-colaneri" : "polynomial lyapunov";
  c.half_degree = half_degree;
  c.dwell_time = 2.7508123456789012;
  c.names = {"stiff", "soft"};
  const int d = half_degree == 1 ? 2 : 3;  // n = 2
  for (int i = 0; i < 2; ++i) {
    c.modes.push_back(awkward_matrix(2, 2, rng, k));
    c.p.push_back(awkward_matrix(d, d, rng, k));
    c.flow_slack.push_back(awkward_matrix(d, d, rng, k));
  }
  c.jumps.push_back({0, 1, awkward_matrix(d, d, rng, k)});
  c.jumps.push_back({1, 0, awkward_matrix(d, d, rng, k)});
  return c;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a.data()[i]) != std::bit_cast<std::uint64_t>(b.data()[i])) return false;
  return true;
}

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("mast_certjson_" + std::to_string(::getpid()) + "_" + name);
}

std::string input_error(const nlohmann::json& j) {
  try {
    ex::lyapunov_certificates_from_json(j, "cert.json");
  } catch (const ex::InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

}  // namespace

TEST(LyapunovCertificateJson, RoundTripIsBitExact) {
  std::mt19937_64 rng(7);
  const std::vector<mp::LyapunovCertificate> written{sample(rng, 1), sample(rng, 2)};
  const fs::path file = temp_file("roundtrip.json");
  ex::write_lyapunov_certificates(file, written);
  const auto read = ex::read_lyapunov_certificates(file);
  fs::remove(file);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t k = 0; k < read.size(); ++k) {
    const auto& a = written[k];
    const auto& b = read[k];
    EXPECT_EQ(b.method, a.method);
    EXPECT_EQ(b.names, a.names);
    EXPECT_EQ(b.half_degree, a.half_degree);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(b.dwell_time), std::bit_cast<std::uint64_t>(a.dwell_time));
    ASSERT_EQ(b.modes.size(), a.modes.size());
    ASSERT_EQ(b.p.size(), a.p.size());
    ASSERT_EQ(b.flow_slack.size(), a.flow_slack.size());
    ASSERT_EQ(b.jumps.size(), a.jumps.size());
    for (std::size_t i = 0; i < a.modes.size(); ++i) {
      EXPECT_TRUE(same_bits(b.modes[i], a.modes[i])) << "certificate " << k << " mode " << i;
      EXPECT_TRUE(same_bits(b.p[i], a.p[i])) << "certificate " << k << " P " << i;
      EXPECT_TRUE(same_bits(b.flow_slack[i], a.flow_slack[i])) << "certificate " << k << " slack " << i;
    }
    for (std::size_t i = 0; i < a.jumps.size(); ++i) {
      EXPECT_EQ(b.jumps[i].from, a.jumps[i].from);
      EXPECT_EQ(b.jumps[i].to, a.jumps[i].to);
      EXPECT_TRUE(same_bits(b.jumps[i].slack, a.jumps[i].slack)) << "certificate " << k << " jump " << i;
    }
  }
}

TEST(LyapunovCertificateJson, FileStatesFormatVersionAndMonomialOrder) {
  std::mt19937_64 rng(1);
  const auto j = ex::lyapunov_certificates_json({sample(rng, 2)});
  EXPECT_EQ(j["format"], "mast-lyapunov-certificates");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["certificates"][0]["monomials"], nlohmann::json::parse("[[2,0],[1,1],[0,2]]"));
  EXPECT_EQ(j["certificates"][0]["jumps"][1]["from"], 1);
  mp::LyapunovCertificate bad = sample(rng, 1);
  bad.p[1](1, 0) = std::nan("");
  try {
    ex::lyapunov_certificates_json({bad});
    ADD_FAILURE() << "a NaN entry was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("certificates[0].p[1][1][0]"), std::string::npos) << e.what();
  }
}

TEST(LyapunovCertificateJson, MalformedFilesNameThePath) {
  std::mt19937_64 rng(2);
  const auto good = ex::lyapunov_certificates_json({sample(rng, 1), sample(rng, 1)});
  EXPECT_EQ(input_error(good), "<no InputError>");

  auto j = good;
  j["certificates"][1]["p"][1][0][1] = "abc";
  std::string e = input_error(j);
  EXPECT_NE(e.find("cert.json: certificates[1].p[1][0][1]: got \"abc\", expected a number"), std::string::npos) << e;

  j = good;
  j["certificates"][0]["p"][0][1] = nlohmann::json::array({1.0});
  e = input_error(j);
  EXPECT_NE(e.find("certificates[0].p[0][1]"), std::string::npos) << e;
  EXPECT_NE(e.find("a row of 2 numbers"), std::string::npos) << e;

  j = good;
  j["certificates"][0]["jumps"][1].erase("to");
  e = input_error(j);
  EXPECT_NE(e.find("certificates[0].jumps[1]: missing key \"to\""), std::string::npos) << e;

  j = good;
  j["certificates"][0]["monomials"][0] = nlohmann::json::array({0, 1});
  e = input_error(j);
  EXPECT_NE(e.find("certificates[0].monomials[0]: got [0,1], expected [1,0]"), std::string::npos) << e;

  j = good;
  j["version"] = 2;
  EXPECT_NE(input_error(j).find("version: got 2, expected 1"), std::string::npos) << input_error(j);

  j = good;
  j["format"] = "something else";
  EXPECT_NE(input_error(j).find("format: got \"something else\""), std::string::npos);

  j = good;
  j["certificates"][0]["half_degree"] = 1.5;
  EXPECT_NE(input_error(j).find("certificates[0].half_degree: got 1.5, expected an integer"), std::string::npos)
      << input_error(j);

  // Not JSON at all: the parser's line and column, with the file.
  const fs::path file = temp_file("broken.json");
  std::ofstream(file) << "{\"format\": \"mast-lyapunov-certificates\",\n \"version\": 1,,}";
  try {
    ex::read_lyapunov_certificates(file);
    ADD_FAILURE() << "broken JSON was read";
  } catch (const ex::InputError& err) {
    EXPECT_NE(std::string(err.what()).find(file.string() + ": not JSON"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("line 2"), std::string::npos) << err.what();
  }
  fs::remove(file);
}
