#include "mast/experiments/traffic_fit/batch_runner.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "mast/experiments/config/config_error.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/progress.hpp"
#include "mast/experiments/runner/run_config.hpp"
#include "mast/experiments/sweep/shared_work.hpp"
#include "mast/experiments/traffic_fit/batch_summary.hpp"
#include "mast/experiments/traffic_fit/vehicle_fit.hpp"

namespace mast::experiments::traffic_fit {
namespace fs = std::filesystem;
using nlohmann::json;

std::string vehicle_record_name(int id) {
  char buf[24];
  std::snprintf(buf, sizeof buf, id < 0 ? "v-%06d" : "v%06d", std::abs(id));
  return buf;
}

namespace {

fs::path record_path(const fs::path& out, int id) { return out / "vehicles" / (vehicle_record_name(id) + ".json"); }

// A killed run leaves the temporary files of write_file_atomically (".name.tmp-PID") behind.
void remove_stale_temporaries(const fs::path& folder) {
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(".", 0) == 0 && n.find(".tmp-") != std::string::npos) fs::remove(e.path());
  }
}

}  // namespace

BatchOutcome run_batch(const BatchConfig& c, const BatchRunOptions& o, SweepCommunicator& comm) {
  const std::vector<fitting::VehicleWindow> plan = c.plan();
  const long n = static_cast<long>(plan.size());
  // Every rank checks (and fails alike, before any barrier) that the folder is this config's.
  const fs::path kept = o.out / "batch.toml";
  const auto before = read_file(kept);
  if (before && *before != o.config_text)
    throw InputError(o.out.string() + " holds the records of another batch config (" + kept.string() +
                     " differs from this one): use another --out, or remove the folder to start again");
  if (comm.rank() == 0) {
    fs::create_directories(o.out / "vehicles");
    if (!before) write_file_atomically(kept, o.config_text);
    remove_stale_temporaries(o.out / "vehicles");
  }
  comm.barrier();

  BatchOutcome outcome;
  outcome.vehicles = n;
  const auto id_of = [&](long i) { return plan[static_cast<std::size_t>(i)].id; };
  const std::vector<long> mine =
      rank_share(n, comm, [&](long i) { return fs::exists(record_path(o.out, id_of(i))); }, &outcome.done_before);
  Progress progress(std::cerr, o.progress && comm.rank() == 0 && stderr_is_terminal(), mine.size(), "vehicles");
  run_on_threads(mine.size(), o.threads, [&](std::size_t k) {
    const auto& w = plan[static_cast<std::size_t>(mine[k])];
    write_file_atomically(record_path(o.out, w.id), fit_vehicle(c, w).dump(1) + "\n");
    progress.step_with_rate();
  });
  progress.finish();
  outcome.ran = static_cast<long>(mine.size());
  comm.barrier();

  json own = json::array();
  for (long i : rank_items(n, comm)) {
    const fs::path p = record_path(o.out, id_of(i));
    const auto text = read_file(p);
    if (!text) throw IoError("cannot read " + p.string());
    own.push_back({{"index", i}, {"record", json::parse(*text)}});
  }
  const auto all = comm.gather(own.dump());
  if (comm.rank() != 0) return outcome;
  std::vector<json> records(static_cast<std::size_t>(n));
  for (const auto& text : all)
    for (auto& r : json::parse(text)) records[r["index"].get<std::size_t>()] = std::move(r["record"]);

  const BatchReport report = summarise_batch(c, plan, std::move(records), o.threads);
  write_file_atomically(o.out / "vehicles.csv", report.vehicles.to_csv());
  write_file_atomically(o.out / "skipped.csv", report.skipped.to_csv());
  write_file_atomically(o.out / "report.md", report.report);
  json summary = o.summary_head;
  summary["outputs"] = report.outputs;
  summary["status"] = {{"success", report.success}, {"message", report.status}};
  // The plotting script reads summary.json: a first copy without the figures' list.
  write_file_atomically(o.out / "summary.json", summary.dump(2) + "\n");
  std::vector<std::string> figures;
  if (o.plot) {
    try {
      draw_figures("traffic_fit_batch.py", o.out, o.figure_formats);
      for (const auto& e : fs::directory_iterator(o.out))
        if (e.path().extension() == ".png") figures.push_back(e.path().filename().string());
      std::sort(figures.begin(), figures.end());
    } catch (const std::exception& e) {
      summary["figures_error"] = e.what();
      std::cerr << "warning: figures not drawn: " << e.what() << "\n";
    }
  }
  summary["files"] = {{"tables", {"vehicles.csv", "skipped.csv"}}, {"figures", figures}};
  write_file_atomically(o.out / "summary.json", summary.dump(2) + "\n");

  const json& counts = report.outputs["counts"];
  outcome.solved = counts["solved"].get<long>();
  outcome.failed = counts["failed"].get<long>();
  outcome.skipped = counts["skipped"].get<long>();
  outcome.success = report.success;
  outcome.status = report.status;
  outcome.table = o.out / "vehicles.csv";
  return outcome;
}

}  // namespace mast::experiments::traffic_fit
