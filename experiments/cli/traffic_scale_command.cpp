#include "mast/experiments/cli/traffic_scale_command.hpp"

#include <chrono>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mast/dynamics/traffic/scale_case.hpp"
#include "mast/experiments/cli/exit_status.hpp"
#include "mast/experiments/cli/mpi_communicator.hpp"
#include "mast/experiments/results/output_directory.hpp"
#include "mast/experiments/results/provenance.hpp"
#include "mast/experiments/traffic/overlap_json.hpp"

namespace mast::experiments {

namespace tr = dynamics::traffic;

CLI::App* add_traffic_scale_command(CLI::App& app, TrafficScaleArgs& a) {
  auto* cmd = app.add_subcommand("traffic-scale",
                                 "Simulate the lane-less scale case at any size (threads; road segments "
                                 "over MPI ranks under mpirun)");
  cmd->add_option("--vehicles", a.vehicles, "Vehicles (three abreast)")->check(CLI::Range(1, 100'000'000));
  cmd->add_option("--duration", a.duration, "Simulated time (s)")->check(CLI::Range(0.0, 1e5));
  cmd->add_option("--road-per-vehicle", a.road_per_vehicle, "Road length per vehicle (m, at least 2)")
      ->check(CLI::Range(2.0, 1e4));
  cmd->add_option("--seed", a.seed, "Seed of the grid's jitter")->check(CLI::Range(0L, std::numeric_limits<long>::max()));
  cmd->add_option("--output-interval", a.output_interval,
                  "Seconds between the states written (a multiple of the 0.1 s step; 0: the first and last)")
      ->check(CLI::Range(0.0, 1e5));
  cmd->add_option("--threads", a.threads, "Threads per rank (0: one per core on one rank, 1 under mpirun)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--out", a.out, "Output folder (default: results/traffic_scale)");
  return cmd;
}

int run_traffic_scale_command(const TrafficScaleArgs& a) {
  tr::LaneLessOptions o = tr::scale_case_options(a.duration);
  o.output_interval = a.output_interval;
  tr::validate_lane_less(tr::TrafficScene{}, {}, o);  // a bad interval before MPI_Init
  auto link = make_segment_link();  // before anything else: MPI_Init under mpirun
  o.threads = a.threads > 0 ? a.threads : link->ranks() > 1 ? 1 : 0;
  const tr::TrafficScene scene = tr::scale_case_scene(a.vehicles, a.road_per_vehicle, static_cast<std::uint64_t>(a.seed));
  const std::filesystem::path out = a.out.empty() ? std::filesystem::path("results") / "traffic_scale" : std::filesystem::path(a.out);
  // An unwritable folder fails before the run, on every rank (the others would otherwise wait
  // for rank 0 in the first exchange).
  std::vector<double> unwritable{0};
  std::string why;
  if (link->rank() == 0) {
    try {
      std::filesystem::create_directories(out);
    } catch (const std::filesystem::filesystem_error& e) {
      unwritable[0] = 1, why = e.what();
    }
  }
  link->max_all(unwritable);
  if (unwritable[0] > 0) {
    if (link->rank() == 0) throw IoError("traffic-scale: cannot create the output folder " + out.string() + ": " + why);
    return exit_io;
  }

  const auto start = std::chrono::steady_clock::now();
  const tr::LaneLessSegmentsResult r = tr::simulate_lane_less_segments(scene, o, *link);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (link->rank() != 0) return exit_ok;

  const tr::LaneLessTrace& trace = r.trace;
  std::ostringstream csv;
  csv << std::setprecision(17) << "t_s,vehicle,x_m,y_m,vx_mps,vy_mps\n";
  for (const tr::TrafficSample& s : trace.samples)
    for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
      const tr::Vehicle& v = s.vehicles[i];
      csv << s.t << ',' << i << ',' << v.x << ',' << v.y << ',' << v.vx << ',' << v.vy << '\n';
    }
  nlohmann::json ranks = nlohmann::json::array();
  for (const tr::SegmentTraffic& t : r.per_rank) {
    const double updates = static_cast<double>(std::max(1L, trace.updates));
    ranks.push_back({{"rank", t.rank},
                     {"segment_back_m", number_or_null(t.cut_back)},
                     {"segment_front_m", number_or_null(t.cut_front)},
                     {"cut_speed_mps", t.cut_speed},
                     {"vehicles_start", t.owned_start},
                     {"vehicles_end", t.owned_end},
                     {"migrated_in", t.migrated_in},
                     {"halo_vehicles_per_update", static_cast<double>(t.ghosts) / static_cast<double>(std::max(1L, t.halo_exchanges))},
                     {"bytes_sent_per_update", 8.0 * static_cast<double>(t.values_sent) / updates},
                     {"messages", t.messages},
                     {"layer_rounds_per_update", static_cast<double>(t.layer_rounds) / updates},
                     {"seconds", t.seconds},
                     {"seconds_in_exchanges", t.link_seconds}});
  }
  nlohmann::json summary = {
      {"vehicles", a.vehicles},
      {"road_length_m", a.road_per_vehicle * a.vehicles},
      {"duration_s", a.duration},
      {"graph_updates", trace.updates},
      {"vehicle_updates", trace.vehicle_updates},
      {"graph_switches", trace.switches.size()},
      {"ranks", link->ranks()},
      {"threads_per_rank", trace.threads},
      {"halo_m", r.traffic.halo},
      {"seconds", seconds},
      {"seconds_per_update", seconds / static_cast<double>(std::max(1L, trace.updates))},
      {"vehicle_updates_per_s", static_cast<double>(trace.vehicle_updates) / seconds},
      {"max_off_road_m", trace.max_off_road},
      {"per_rank", ranks}};
  summary.update(traffic::overlap_json(trace.overlaps));
  const nlohmann::json doc = {{"command", "traffic-scale"}, {"outputs", summary}, {"provenance", provenance("", static_cast<std::uint64_t>(a.seed))}};
  write_file_atomically(out / "trajectories.csv", csv.str());
  write_file_atomically(out / "summary.json", doc.dump(2) + "\n");
  if (a.json) {
    std::cout << nlohmann::json{{"success", true}, {"out", out.string()}, {"outputs", summary}}.dump() << "\n";
  } else if (!a.quiet) {
    std::cout << "ok: " << a.vehicles << " vehicles, " << trace.updates << " updates on " << link->ranks()
              << " rank(s) x " << trace.threads << " thread(s) in " << std::setprecision(3) << seconds << " s ("
              << std::setprecision(4) << static_cast<double>(trace.vehicle_updates) / seconds
              << " vehicle-updates/s), " << trace.overlaps.events << " overlap events -> " << out.string() << "\n";
  }
  return exit_ok;
}

}  // namespace mast::experiments
