#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/results/sha256.hpp"

namespace fs = std::filesystem;
using namespace mast::experiments;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("mast_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Sha256, MatchesFipsVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Provenance, RecordsHashSeedAndVersions) {
  const auto p = provenance("x = 1\n", 42);
  EXPECT_EQ(p["config_sha256"], sha256_hex("x = 1\n"));
  EXPECT_EQ(p["seed"], 42);
  EXPECT_EQ(p["mast_version"], mast_version());
  EXPECT_TRUE(p["libraries"].contains("ipopt"));
  EXPECT_TRUE(p["libraries"].contains("nlopt"));
  EXPECT_TRUE(p["libraries"].contains("eigen"));
  EXPECT_FALSE(std::string(p["git_revision"]).empty());
}

TEST(OutputDirectory, AtomicWriteReplacesWholeFile) {
  const fs::path d = fresh_dir("atomic");
  write_file_atomically(d / "a.txt", "first");
  write_file_atomically(d / "a.txt", "second");
  EXPECT_EQ(slurp(d / "a.txt"), "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
  fs::remove_all(d);
}

TEST(OutputDirectory, UncommittedRunLeavesPreviousResultsUntouched) {
  const fs::path d = fresh_dir("staged");
  {
    StagedOutput good(d / "out");
    good.write("summary.json", "good");
    good.commit();
  }
  {
    StagedOutput failing(d / "out");
    failing.write("summary.json", "half");
    // no commit: as if the run threw
  }
  EXPECT_EQ(slurp(d / "out" / "summary.json"), "good");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++entries;
  EXPECT_EQ(entries, 1);  // the staging folder was removed
  {
    StagedOutput next(d / "out");
    next.write("summary.json", "newer");
    next.commit();
  }
  EXPECT_EQ(slurp(d / "out" / "summary.json"), "newer");
  fs::remove_all(d);
}
