#include "mast/experiments/cli/sweep_command.hpp"

#include <iostream>
#include <nlohmann/json.hpp>

#include "mast/experiments/cli/mpi_communicator.hpp"
#include "mast/experiments/runner/run_config.hpp"
#include "mast/experiments/runner/suite.hpp"

namespace mast::experiments {

CLI::App* add_sweep_command(CLI::App& app, SweepArgs& a) {
  auto* cmd = app.add_subcommand("sweep", "Run every point of a sweep file (threads; MPI ranks under mpirun)");
  cmd->add_option("sweep", a.file, "Sweep file (TOML, [sweep] and [[parameter]])")->required();
  cmd->add_option("--out", a.out, "Output folder (default: results/<sweep name>)");
  cmd->add_option("--threads", a.threads, "Points run at once in this process")->check(CLI::Range(1, 1024));
  cmd->add_flag("--plot", a.plot, "Draw the sweep's figure (each output against the parameters)");
  cmd->add_option("--figure-formats", a.figure_formats,
                  "Figures with --plot: png (default), and pdf and/or svg beside it, e.g. png,pdf,svg");
  cmd->add_flag("--no-progress", a.no_progress, "No progress line, even on a terminal");
  return cmd;
}

int run_sweep_command(const SweepArgs& a, const ExperimentKinds& kinds) {
  const std::string formats = check_figure_formats(a.figure_formats);  // bad input before MPI_Init
  auto comm = make_sweep_communicator();  // before anything else: MPI_Init
  const SweepSpec spec = load_sweep(a.file);
  SweepRunOptions o;
  o.out = a.out.empty() ? std::filesystem::path("results") / spec.file.stem() : std::filesystem::path(a.out);
  o.threads = a.threads;
  o.progress = !a.no_progress;
  o.figure_formats = formats;
  const SweepOutcome r = run_sweep(kinds, spec, o, *comm);
  if (comm->rank() != 0) return 0;
  if (a.plot) draw_sweep_figure(o.out, formats);
  if (a.json) {
    std::cout << nlohmann::json{{"points", r.points}, {"ran", r.ran},       {"skipped", r.skipped},
                                {"failed", r.failed}, {"ranks", comm->size()}, {"table", r.table.string()}}
                     .dump()
              << "\n";
  } else {
    (r.failed ? std::cerr : std::cout) << (r.failed ? "FAILED: " : "ok: ") << "sweep of " << r.points << " points ("
                                       << r.ran << " run now, " << r.skipped << " done before, " << r.failed
                                       << " failed) on " << comm->size() << " rank(s) -> " << r.table.string() << "\n";
  }
  return r.failed ? 1 : 0;
}

}  // namespace mast::experiments
