// `mast certify --certificate` then `mast check-certificate` as a user runs them: the shipped
// Geromel-Colaneri pair's certificates are verified, a tampered file is rejected with a nonzero
// exit naming the inequality, and a malformed one with the JSON path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/run_mast.hpp"

namespace fs = std::filesystem;

namespace {

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("mast_check_certificate_" + std::to_string(::getpid()) + "_" + name);
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(std::ifstream(p)); }

void write_json(const fs::path& p, const nlohmann::json& j) { std::ofstream(p) << j.dump(1); }

// The pair's certificates, written once by `mast certify --certificate` and removed at exit.
struct PairCertificates {
  fs::path file = temp_file("pair.json");
  PairCertificates() {
    const auto r = mast::testing::run_mast(
        "certify " + std::string(MAST_SOURCE_DIR) + "/docs/examples/dwell_time/geromel_colaneri_pair.toml --certificate " +
        file.string());
    EXPECT_EQ(r.code, 0) << r.out;
  }
  ~PairCertificates() {
    std::error_code ec;
    fs::remove(file, ec);
  }
};

const fs::path& pair_certificates() {
  static const PairCertificates certificates;
  return certificates.file;
}

}  // namespace

TEST(CheckCertificateCommand, CertifiedPairIsVerified) {
  const auto& file = pair_certificates();
  ASSERT_TRUE(fs::exists(file));
  const auto j = read_json(file);
  EXPECT_EQ(j["format"], "mast-lyapunov-certificates");
  bool has_gc = false;
  for (const auto& c : j["certificates"]) has_gc = has_gc || c["method"] == "geromel-colaneri";
  EXPECT_TRUE(has_gc) << j.dump().substr(0, 400);

  const auto r = mast::testing::run_mast("check-certificate " + file.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("geromel-colaneri (N = 1, T = 2.75"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("verified, smallest margin"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("REJECTED"), std::string::npos) << r.out;

  const auto rj = mast::testing::run_mast("check-certificate " + file.string() + " --json", true);
  ASSERT_EQ(rj.code, 0) << rj.out << rj.err;
  const auto v = nlohmann::json::parse(rj.out);
  EXPECT_TRUE(v["verified"].get<bool>());
  for (const auto& c : v["certificates"]) {
    EXPECT_TRUE(c["verified"].get<bool>());
    EXPECT_GT(c["smallest_margin"].get<double>(), 0);
    EXPECT_TRUE(c["first_failure"].is_null());
  }
  std::printf("[ cert ] check-certificate on the pair: %s\n", r.out.c_str());
}

TEST(CheckCertificateCommand, TamperedFileIsRejected) {
  auto j = read_json(pair_certificates());
  bool tampered = false;
  for (auto& c : j["certificates"]) {
    if (c["method"] == "geromel-colaneri") {
      c["dwell_time"] = 2.0;  // below the 2.70 s of an unstable periodic switching sequence
      tampered = true;
    }
  }
  ASSERT_TRUE(tampered);
  const fs::path file = temp_file("short.json");
  write_json(file, j);
  const auto r = mast::testing::run_mast("check-certificate " + file.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("REJECTED: switch mode"), std::string::npos) << r.out;

  const auto rj = mast::testing::run_mast("check-certificate --json " + file.string(), true);
  EXPECT_EQ(rj.code, 1) << rj.out << rj.err;
  const auto v = nlohmann::json::parse(rj.out);
  EXPECT_FALSE(v["verified"].get<bool>());
  fs::remove(file);
}

TEST(CheckCertificateCommand, MalformedAndInconsistentFilesAreBadInput) {
  auto j = read_json(pair_certificates());
  j["certificates"][0]["p"][0][0][1] = "abc";
  const fs::path file = temp_file("malformed.json");
  write_json(file, j);
  auto r = mast::testing::run_mast("check-certificate " + file.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(file.string() + ": certificates[0].p[0][0][1]: got \"abc\""), std::string::npos) << r.out;

  j = read_json(pair_certificates());
  j["certificates"][0]["p"].push_back(j["certificates"][0]["p"][0]);  // one P too many
  write_json(file, j);
  r = mast::testing::run_mast("check-certificate " + file.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(file.string() + ": certificates[0]: certificate:"), std::string::npos) << r.out;
  fs::remove(file);

  r = mast::testing::run_mast("check-certificate " + temp_file("absent.json").string());
  EXPECT_EQ(r.code, 3) << r.out;
}
