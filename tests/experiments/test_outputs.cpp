// What the results carry beyond the numbers: provenance (CSDP version, compiler, build type,
// command line, hashes of the data files read, schema_version) in summary.json and in the JSON
// of `mast fit` and `mast certify`; figures in PDF and SVG beside the PNG; configs without their
// [thesis] comparison block; progress lines on a terminal only.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "mast/experiments/results/progress.hpp"
#include "mast/common/csv_table.hpp"
#include "tests/support/run_mast.hpp"
#include "tests/support/shipped_config_run.hpp"
#include "tests/support/text_file.hpp"

namespace fs = std::filesystem;
using mast::testing::run_mast;
using mast::testing::shipped_config;
using mast::testing::slurp;
using nlohmann::json;

namespace {

// The standard output of a shell command (sha256sum, dpkg-query: computed outside mast).
std::string shell_output(const std::string& cmd) {
  std::string out;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  ::pclose(pipe);
  return out;
}

std::string sha256sum(const fs::path& file) {
  const std::string out = shell_output("sha256sum '" + file.string() + "'");
  return out.substr(0, out.find(' '));
}

// The fields every provenance object carries, whatever wrote it.
void expect_common_provenance(const json& p) {
  for (const char* k : {"mast_version", "git_revision", "config_sha256", "seed", "started_utc", "libraries",
                        "compiler", "build_type", "command_line", "data_files"})
    EXPECT_TRUE(p.contains(k)) << k << " in " << p.dump();
  EXPECT_TRUE(std::regex_match(p["compiler"].get<std::string>(), std::regex("(gcc|clang) [0-9]+\\.[0-9]+\\.[0-9]+")))
      << p["compiler"];
  EXPECT_EQ(p["build_type"], MAST_TEST_BUILD_TYPE);
  for (const char* lib : {"cgal", "csdp", "eigen", "ipopt", "nlopt"}) EXPECT_TRUE(p["libraries"].contains(lib)) << lib;
  // CSDP has no version macro: the version of the Debian package that holds its header.
  const std::string dpkg = shell_output("dpkg-query -W -f='${Version}' libsdp-dev 2>/dev/null");
  EXPECT_FALSE(dpkg.empty()) << "libsdp-dev is not installed";
  EXPECT_EQ(p["libraries"]["csdp"], dpkg);
  EXPECT_TRUE(p["data_files"].is_array());
}

class Outputs : public mast::testing::ShippedConfigRun {};

TEST_F(Outputs, RunRecordsProvenanceWithTheDataFileHashAndCommandLine) {
  const fs::path cfg = shipped_config("traffic_fit", "fcdata_follower");
  const fs::path data = cfg.parent_path() / "data" / "veh24.FCdata";
  const auto r = run_mast("run " + cfg.string() + " --no-plot --set fit.compare_solver= --out " +
                          (dir_ / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const json s = json::parse(slurp(dir_ / "out" / "summary.json"));
  EXPECT_EQ(s["schema_version"], 1);
  const json& p = s["provenance"];
  expect_common_provenance(p);
  EXPECT_EQ(p["config_sha256"].get<std::string>().size(), 64u);
  const std::string cl = p["command_line"];
  EXPECT_NE(cl.find("run " + cfg.string() + " --no-plot"), std::string::npos) << cl;
  EXPECT_NE(cl.find("--out " + (dir_ / "out").string()), std::string::npos) << cl;
  ASSERT_EQ(p["data_files"].size(), 1u) << p["data_files"];
  const json& f = p["data_files"][0];
  EXPECT_EQ(fs::canonical(f["path"].get<std::string>()), fs::canonical(data));
  EXPECT_EQ(f["sha256"], sha256sum(data));
  EXPECT_EQ(f["bytes"].get<std::uintmax_t>(), fs::file_size(data));
}

TEST_F(Outputs, RunWithoutDataFilesHasAnEmptyList) {
  const fs::path cfg = fs::path(MAST_SOURCE_DIR) / "experiments" / "time_optimal" / "tuning_grid.toml";
  const auto r = run_mast("run " + cfg.string() + " --no-plot --out " + (dir_ / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const json s = json::parse(slurp(dir_ / "out" / "summary.json"));
  EXPECT_EQ(s["schema_version"], 1);
  expect_common_provenance(s["provenance"]);
  EXPECT_EQ(s["provenance"]["data_files"], json::array());
  EXPECT_EQ(s["provenance"]["config_sha256"], sha256sum(dir_ / "out" / "tuning_grid.toml"));
}

TEST_F(Outputs, FitTrafficJsonCarriesTheSameProvenance) {
  const fs::path cfg = shipped_config("traffic_fit", "fcdata_follower");
  // The data given on the command line, a copy under another name: its own path and hash.
  const fs::path data = dir_ / "copy.FCdata";
  fs::copy_file(cfg.parent_path() / "data" / "veh24.FCdata", data);
  const auto r = run_mast("fit traffic --data " + data.string() + " --config " + cfg.string() + " --json", true);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["schema_version"], 1);
  const json& p = j["provenance"];
  expect_common_provenance(p);
  EXPECT_EQ(p["config_sha256"], sha256sum(cfg));
  EXPECT_NE(p["command_line"].get<std::string>().find("fit traffic --data " + data.string()), std::string::npos);
  ASSERT_EQ(p["data_files"].size(), 1u);
  EXPECT_EQ(p["data_files"][0]["path"], data.string());
  EXPECT_EQ(p["data_files"][0]["sha256"], sha256sum(data));
  EXPECT_EQ(p["data_files"][0]["bytes"].get<std::uintmax_t>(), fs::file_size(data));
}

TEST_F(Outputs, FitKThetaJsonHashesTheFlightLog) {
  std::ofstream(dir_ / "log.csv") << "t,x,y,pitch_cmd,roll_cmd\n"
                                  << [] {
                                       std::ostringstream s;
                                       for (int i = 0; i < 400; ++i) {
                                         const double t = 0.01 * i, u = (i / 50) % 2 ? 0.05 : -0.05;
                                         s << t << "," << 0.2 * t * t * u << "," << 0.1 * t * u << "," << u << ","
                                           << u << "\n";
                                       }
                                       return s.str();
                                     }();
  const auto r = run_mast("fit ktheta --log " + (dir_ / "log.csv").string() + " --axis x --json", true);
  ASSERT_LE(r.code, 1) << r.err;  // the fit may or may not converge on this log: the record is the point
  const json j = json::parse(r.out);
  EXPECT_EQ(j["schema_version"], 1);
  const json& p = j["provenance"];
  expect_common_provenance(p);
  EXPECT_TRUE(p["config_sha256"].is_null());
  EXPECT_NE(p["command_line"].get<std::string>().find("fit ktheta --log " + (dir_ / "log.csv").string() + " --axis x"),
            std::string::npos);
  ASSERT_EQ(p["data_files"].size(), 1u);
  EXPECT_EQ(p["data_files"][0]["sha256"], sha256sum(dir_ / "log.csv"));
}

TEST_F(Outputs, CertifyJsonCarriesProvenanceOfTheModeFamily) {
  const fs::path file = dir_ / "modes.toml";
  std::ofstream(file) << "[[modes]]\nA = [[0.0, 1.0], [-2.0, -1.0]]\n[[modes]]\nA = [[0.0, 1.0], [-8.0, -1.0]]\n";
  const auto r = run_mast("certify " + file.string() + " --json", true);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["schema_version"], 1);
  expect_common_provenance(j["provenance"]);
  EXPECT_EQ(j["provenance"]["config_sha256"], sha256sum(file));
  EXPECT_NE(j["provenance"]["command_line"].get<std::string>().find("certify " + file.string() + " --json"),
            std::string::npos);
  EXPECT_TRUE(j["dwell_time"].is_number()) << r.out;  // the certificate itself is still there
  EXPECT_TRUE(r.err.empty()) << "no progress lines when stderr is not a terminal: " << r.err;
}

TEST_F(Outputs, FiguresInPdfAndSvgBesideThePng) {
  const fs::path cfg = fs::path(MAST_SOURCE_DIR) / "experiments" / "time_optimal" / "tuning_grid.toml";
  const auto r = run_mast("run " + cfg.string() + " --figure-formats pdf,svg --out " + (dir_ / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const json s = json::parse(slurp(dir_ / "out" / "summary.json"));
  ASSERT_FALSE(s.contains("figures_error")) << s["figures_error"];
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "out")) {
    if (e.path().extension() != ".png") continue;
    ++pngs;
    fs::path pdf = e.path(), svg = e.path();
    pdf.replace_extension(".pdf");
    svg.replace_extension(".svg");
    ASSERT_TRUE(fs::exists(pdf)) << pdf;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_EQ(slurp(pdf).substr(0, 4), "%PDF") << pdf;
    const std::string head = slurp(svg).substr(0, 200);
    EXPECT_TRUE(head.rfind("<?xml", 0) == 0 || head.rfind("<svg", 0) == 0) << head;
    EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
  }
  EXPECT_GE(pngs, 2);
  EXPECT_EQ(s["files"]["figures"].size(), 3u * static_cast<std::size_t>(pngs)) << s["files"]["figures"];
  // The default draws PNG only.
  const auto plain = run_mast("run " + cfg.string() + " --out " + (dir_ / "plain").string());
  ASSERT_EQ(plain.code, 0) << plain.out;
  for (const auto& e : fs::directory_iterator(dir_ / "plain"))
    EXPECT_TRUE(e.path().extension() != ".pdf" && e.path().extension() != ".svg") << e.path();
}

TEST_F(Outputs, BadFigureFormatsAreBadInput) {
  const fs::path cfg = fs::path(MAST_SOURCE_DIR) / "experiments" / "time_optimal" / "tuning_grid.toml";
  for (const char* bad : {"jpg", "png,,pdf", "PDF", ""}) {
    const auto r = run_mast("run " + cfg.string() + " --figure-formats '" + std::string(bad) + "' --out " + (dir_ / "bad").string());
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("is not a figure format (expected a comma-separated list of png, pdf, svg)"),
              std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << "nothing runs on bad input";
  }
  const auto suite = run_mast("suite --only nothing --figure-formats gif --out " + (dir_ / "suite").string());
  EXPECT_EQ(suite.code, 2) << suite.out;
  const auto sweep = run_mast("sweep nothing.toml --figure-formats tiff");
  EXPECT_EQ(sweep.code, 2) << sweep.out;
  EXPECT_NE(sweep.out.find("'tiff' is not a figure format"), std::string::npos) << sweep.out;
}

// ---- [thesis] blocks are optional ----

// The config text without its [thesis] table and without the thesis_* keys of other tables.
std::string without_thesis(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  bool in_thesis = false;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    const std::string t = first == std::string::npos ? "" : line.substr(first);
    if (!t.empty() && t[0] == '[') in_thesis = t.rfind("[thesis]", 0) == 0;
    if (in_thesis || t.rfind("thesis_", 0) == 0) continue;
    out += line + "\n";
  }
  return out;
}

// Removes every key starting with "thesis" at any depth.
json strip_thesis(const json& j) {
  if (j.is_object()) {
    json out = json::object();
    for (const auto& [k, v] : j.items())
      if (k.rfind("thesis", 0) != 0) out[k] = strip_thesis(v);
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    for (const auto& v : j) out.push_back(strip_thesis(v));
    return out;
  }
  return j;
}

bool has_thesis_key(const json& j) {
  if (j.is_object())
    for (const auto& [k, v] : j.items())
      if (k.rfind("thesis", 0) == 0 || has_thesis_key(v)) return true;
  if (j.is_array())
    for (const auto& v : j)
      if (has_thesis_key(v)) return true;
  return false;
}

struct ThesisCase {
  std::string folder, name;
  std::vector<std::string> differ;  // outputs (and CSV columns) that depend on the thesis's numbers
};

void PrintTo(const ThesisCase& c, std::ostream* os) { *os << c.folder << "/" << c.name; }

class WithoutThesis : public mast::testing::ShippedConfigRun, public ::testing::WithParamInterface<ThesisCase> {};

TEST_P(WithoutThesis, RunsAndMatchesTheFullConfigBesideTheThesisFields) {
  const ThesisCase& c = GetParam();
  const fs::path cfg = shipped_config(c.folder, c.name);
  const std::string full_text = slurp(cfg);
  ASSERT_NE(full_text.find("[thesis]"), std::string::npos) << "the shipped config has a [thesis] block";
  // Beside the shipped config, so relative paths resolve the same.
  const fs::path stripped = dir_ / (c.name + ".toml");
  std::ofstream(stripped) << without_thesis(full_text);
  ASSERT_EQ(slurp(stripped).find("thesis_"), std::string::npos);
  const auto full = run_mast("run " + cfg.string() + " --no-plot --out " + (dir_ / "full").string());
  ASSERT_EQ(full.code, 0) << full.out;
  const auto bare = run_mast("run " + stripped.string() + " --out " + (dir_ / "bare").string());  // with figures
  ASSERT_EQ(bare.code, 0) << bare.out;
  const json f = json::parse(slurp(dir_ / "full" / "summary.json"));
  const json b = json::parse(slurp(dir_ / "bare" / "summary.json"));
  EXPECT_FALSE(b.contains("figures_error")) << b["figures_error"];
  EXPECT_FALSE(b["files"]["figures"].empty());
  EXPECT_TRUE(has_thesis_key(f["outputs"]) || has_thesis_key(f["inputs"]));
  EXPECT_FALSE(has_thesis_key(b["outputs"])) << b["outputs"].dump();
  EXPECT_FALSE(has_thesis_key(b["inputs"])) << b["inputs"].dump();
  json fo = strip_thesis(f["outputs"]), bo = b["outputs"];
  for (const auto& k : c.differ) fo.erase(k), bo.erase(k);
  EXPECT_EQ(bo, fo);
  EXPECT_EQ(b["inputs"], strip_thesis(f["inputs"]));
  // Every table: the same columns less the thesis's, with the same values.
  for (const auto& file : f["files"]["tables"]) {
    const std::string name = file;
    if (fs::path(name).extension() != ".csv") continue;
    const auto ft = mast::common::CsvTable::parse(slurp(dir_ / "full" / name), name);
    const auto bt = mast::common::CsvTable::parse(slurp(dir_ / "bare" / name), name);
    std::vector<std::string> kept;
    for (const auto& col : ft.columns())
      if (col.rfind("thesis", 0) != 0) kept.push_back(col);
    EXPECT_EQ(bt.columns(), kept) << name;
    for (const auto& col : kept) {
      if (std::find(c.differ.begin(), c.differ.end(), col) != c.differ.end()) continue;
      const auto& x = ft.column(col);
      const auto& y = bt.column(col);
      ASSERT_EQ(x.size(), y.size()) << name << " " << col;
      for (std::size_t i = 0; i < x.size(); ++i)
        EXPECT_TRUE(x[i] == y[i] || (std::isnan(x[i]) && std::isnan(y[i]))) << name << " " << col << " row " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, WithoutThesis,
    ::testing::Values(ThesisCase{"consensus", "exchange_rate_study", {}},
                      ThesisCase{"consensus", "range_switching", {}},
                      ThesisCase{"consensus_tracking", "leader_follower_phase_plane", {}},
                      // t_mean averages the thesis's sampling periods, or every period without them.
                      ThesisCase{"consensus_tracking", "sampling_time_study", {"t_mean_s", "consensus_minus_mean_s"}},
                      ThesisCase{"protocol", "efficiency", {}},
                      ThesisCase{"protocol", "burst_loss", {}},
                      ThesisCase{"protocol", "setup", {}}),
    [](const auto& info) { return info.param.name; });

// ---- progress lines ----

TEST(Progress, RewritesOneLineOnATerminal) {
  std::ostringstream out;
  {
    mast::experiments::Progress p(out, true, 3, "fits");
    p.step("seed 1");
    p.step("seed 10");
    p.step();
    EXPECT_EQ(p.done(), 3u);
  }  // finished: a newline
  EXPECT_EQ(out.str(), "\r[1/3] fits: seed 1\r[2/3] fits: seed 10\r[3/3] fits         \n");
}

// Many equal steps from several threads (a sweep's points): every step counted once, each line
// with a rate and the time left, the last with none left.
TEST(Progress, StepsWithRateFromThreads) {
  std::ostringstream out;
  {
    mast::experiments::Progress p(out, true, 40, "sweep points");
    std::vector<std::thread> pool;
    for (int t = 0; t < 4; ++t)
      pool.emplace_back([&] {
        for (int i = 0; i < 10; ++i) p.step_with_rate();
      });
    for (auto& t : pool) t.join();
    EXPECT_EQ(p.done(), 40u);
  }
  const std::string s = out.str();
  EXPECT_EQ(std::count(s.begin(), s.end(), '\r'), 40);
  EXPECT_NE(s.find("[40/40] sweep points: "), std::string::npos) << s;
  EXPECT_NE(s.find(" per s, 0 s left"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '\n');
}

TEST(Progress, UnknownTotalAndExplicitFinish) {
  std::ostringstream out;
  mast::experiments::Progress p(out, true, 0, "certify");
  p.step("morse");
  p.finish();
  p.finish();  // once
  EXPECT_EQ(out.str(), "\r[1] certify: morse\n");
}

TEST(Progress, PrintsNothingWhenNotATerminal) {
  std::ostringstream out;
  {
    mast::experiments::Progress p(out, false, 5, "fits");
    for (int i = 0; i < 5; ++i) p.step("x");
    EXPECT_EQ(p.done(), 5u);
  }
  EXPECT_EQ(out.str(), "");
  // Under the test runner stderr is not a terminal, or progress is off: on_stderr is disabled then.
  if (!mast::experiments::stderr_is_terminal()) {
    EXPECT_FALSE(mast::experiments::Progress::on_stderr(3, "x").enabled());
  }
  mast::experiments::set_progress_allowed(false);
  EXPECT_FALSE(mast::experiments::Progress::on_stderr(3, "x").enabled());
  mast::experiments::set_progress_allowed(true);
}

}  // namespace
