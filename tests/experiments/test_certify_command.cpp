// `mast certify` as a user runs it: JSON keys, the published-example numbers it reproduces, and
// bad files named with line and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/run_mast.hpp"

namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("mast_certify_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(CertifyCommand, JsonHasEveryCertificateAndTheWitness) {
  const auto file = write("pair.toml",
                          "[[modes]]\nname = \"stiff\"\nA = [[0.0, 1.0], [-10.0, -1.0]]\n"
                          "[[modes]]\nname = \"soft\"\nA = [[0.0, 1.0], [-0.1, -0.5]]\n");
  const auto r = mast::testing::run_mast("certify " + file.string() + " --json", true);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"morse", "lyapunov", "lmi", "common_lyapunov", "lower_bound", "witness", "status"})
    EXPECT_TRUE(j.contains(key)) << key;
  const double lower = j["lower_bound"], lmi = j["lmi"], morse = j["morse"], lyapunov = j["lyapunov"];
  EXPECT_GT(lower, 0);
  EXPECT_LE(lower, lmi);
  EXPECT_LE(lmi, morse);
  EXPECT_LE(morse, lyapunov * (1 + 1e-4));
  EXPECT_FALSE(j["common_lyapunov"]["feasible"].get<bool>());
  EXPECT_TRUE(j["lmi_certificate"]["check"]["passed"].get<bool>());
  EXPECT_GT(j["witness"]["spectral_radius"].get<double>(), 1.0);
  EXPECT_EQ(j["witness"]["modes"][0], "stiff");
  fs::remove(file);
}

TEST(CertifyCommand, NonHurwitzModeIsNamedWithLineAndRightmostEigenvalue) {
  const auto file = write("bad.toml",
                          "[[modes]]\nA = [[-1.0, 0.0], [0.0, -2.0]]\n"
                          "[[modes]]\nname = \"climb\"\nA = [[0.0, 1.0], [-10.0, 0.5]]\n");
  const auto r = mast::testing::run_mast("certify " + file.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(":5:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("modes[1].A"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("climb is not Hurwitz"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.25"), std::string::npos) << r.out;
  fs::remove(file);
}

TEST(CertifyCommand, MalformedMatricesAndFamiliesAreRejectedWithTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[[modes]]\nA = [[0.0, 1.0], [-1.0]]\n", "'modes[0].A[1]' = [-1.0] is a row of 1 elements"},
      {"[[modes]]\nA = [[0.0, 1.0, 2.0], [-1.0, -1.0, 0.0]]\n", "expected a square matrix"},
      {"[[modes]]\nA = [[-1.0]]\n[[modes]]\nA = [[-1.0, 0.0], [0.0, -1.0]]\n", "every mode must be 1x1"},
      {"[family]\nkind = \"consensus\"\ndamping = 1.0\nagents = 3\n[[family.graphs]]\nedges = [[0, 1]]\n",
       "not connected"},
      {"[family]\nkind = \"consensus\"\ndamping = 1.0\nagents = 3\n[[family.graphs]]\nedges = [[0, 3]]\n",
       "edges[0][1]' = 3 is not a valid agent id"},
      {"[family]\nkind = \"swarm\"\ndamping = 1.0\nagents = 3\n", "kind"},
      {"[[modes]]\nA = [[-1.0]]\n[certificate]\nlmi_max_dimensions = 3\n", "unknown key"},
      {"[[modes]]\nA = [[-1.0]]\n[certificate]\npenalty_margin = 0.5\n", "'certificate.penalty_margin' = 0.5"},
  };
  for (const auto& [text, expected] : cases) {
    const auto file = write("malformed.toml", text);
    const auto r = mast::testing::run_mast("certify " + file.string());
    EXPECT_EQ(r.code, 2) << text << "\n" << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << text << "\n" << r.out;
    EXPECT_NE(r.out.find("malformed.toml:"), std::string::npos) << r.out;
    fs::remove(file);
  }
}

TEST(CertifyCommand, GeneratedConsensusFamilyFromEdgesAndPositions) {
  const auto file = write("consensus.toml",
                          "[family]\nkind = \"consensus\"\nform = \"centroid\"\ndamping = 1.0\nagents = 3\nrange = 50.0\n"
                          "[[family.graphs]]\nname = \"path\"\nedges = [[0, 1], [1, 2]]\n"
                          "[[family.graphs]]\nname = \"close\"\npositions = [[0.0, 0.0], [30.0, 0.0], [45.0, 10.0]]\n");
  const auto r = mast::testing::run_mast("certify " + file.string() + " --json", true);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dimension"], 4);
  EXPECT_EQ(j["modes"][1]["name"], "close");
  EXPECT_FALSE(j["lmi"].is_null() && j["common_lyapunov"].is_null());
  fs::remove(file);
}

// The one published number checked (docs/dwell_time.md): T = 0.6222 s in Briat's example script
// for SCL 78 (2015), the minimum dwell time of A1 = [0 1; -2 -1], A2 = [0 1; -9 -1].
TEST(CertifyCommand, BriatPairMatchesThePublishedDwellTime) {
  const auto r = mast::testing::run_mast(
      "certify " + std::string(MAST_SOURCE_DIR) + "/docs/examples/dwell_time/briat_pair.toml --json", true);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["lmi"].get<double>(), 0.6222, 1e-3 * 0.6222);
  EXPECT_LE(j["lower_bound"].get<double>(), j["lmi"].get<double>());
}

TEST(CertifyCommand, ShippedSmallExamplesAllCertify) {
  for (const char* name : {"geromel_colaneri_pair", "rotating_foci", "consensus_path_and_complete"}) {
    const auto r = mast::testing::run_mast(
        "certify " + std::string(MAST_SOURCE_DIR) + "/docs/examples/dwell_time/" + name + ".toml --json", true);
    ASSERT_EQ(r.code, 0) << name << ": " << r.out << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const std::string status = j["status"];
    EXPECT_TRUE(status == "stable under arbitrary switching" || status == "dwell time certified" ||
                status == "dwell time certified; faster switching can be unstable")
        << name << ": " << status;
    EXPECT_GE(j["dwell_time"].get<double>(), j["lower_bound"].is_null() ? 0.0 : j["lower_bound"].get<double>()) << name;
  }
}

TEST(CertifyCommand, BoundsChoosesWhatIsComputedAndPolynomialDegreesAreReported) {
  const auto file = write("pair_bounds.toml",
                          "[[modes]]\nA = [[0.0, 1.0], [-10.0, -1.0]]\n[[modes]]\nA = [[0.0, 1.0], [-0.1, -0.5]]\n"
                          "[certificate]\npolynomial_degrees = [4, 6]\n");
  const auto all = mast::testing::run_mast("certify " + file.string() + " --json", true);
  ASSERT_EQ(all.code, 0) << all.out << all.err;
  const auto j = nlohmann::json::parse(all.out);
  ASSERT_EQ(j["polynomial"].size(), 2u);
  EXPECT_EQ(j["polynomial"][0]["degree"], 4);
  EXPECT_EQ(j["polynomial"][1]["degree"], 6);
  EXPECT_LT(j["polynomial"][1]["dwell_time"].get<double>(), j["lmi"].get<double>());
  EXPECT_EQ(j["best"], "polynomial");
  const auto some = mast::testing::run_mast("certify " + file.string() + " --json --bounds morse,lmi", true);
  ASSERT_EQ(some.code, 0) << some.out << some.err;
  const auto k = nlohmann::json::parse(some.out);
  EXPECT_TRUE(k["lyapunov"].is_null());
  EXPECT_TRUE(k["lower_bound"].is_null());
  EXPECT_TRUE(k["polynomial"].empty());
  EXPECT_NEAR(k["lmi"].get<double>(), j["lmi"].get<double>(), 1e-12);
  const auto bad = mast::testing::run_mast("certify " + file.string() + " --bounds morse,sos");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("unknown bound 'sos'"), std::string::npos) << bad.out;
  const auto odd = write("pair_odd.toml",
                         "[[modes]]\nA = [[0.0, 1.0], [-10.0, -1.0]]\n[[modes]]\nA = [[0.0, 1.0], [-0.1, -0.5]]\n"
                         "[certificate]\npolynomial_degrees = [4, 5]\n");
  const auto r = mast::testing::run_mast("certify " + odd.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("polynomial_degrees[1]"), std::string::npos) << r.out;
  fs::remove(file);
  fs::remove(odd);
}
