#pragma once
// Runs the points of a sweep: in parallel threads, and across MPI ranks
// through a communicator the command line provides. Every finished point is its own results
// folder, committed atomically by run_config (points/p000042/ or points/p000042.failed/), or an
// error file written atomically (points/p000042.error.json) when its config was refused; a
// restarted sweep skips what is there and runs the rest. The final table (sweep.csv, sweep.md,
// sweep.json) gathers every point in point order, so it does not depend on threads or ranks.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mast/experiments/runner/experiment.hpp"
#include "mast/experiments/sweep/sweep_spec.hpp"

namespace mast::experiments {

/// The ranks of a distributed run; the default is one rank (threads only).
class SweepCommunicator {
 public:
  virtual ~SweepCommunicator() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  virtual void barrier() {}
  /// Every rank's text, on rank 0 (other ranks get an empty vector).
  virtual std::vector<std::string> gather(const std::string& mine) { return {mine}; }
};

struct SweepRunOptions {
  std::filesystem::path out;
  int threads = 1;
  bool plot = false;      // draw each point's figures
  std::string figure_formats = "png";  // of those figures: check_figure_formats' form
  bool progress = true;   // on a terminal only: points done, rate, time left
};

struct SweepOutcome {
  long points = 0, ran = 0, skipped = 0, failed = 0;  // failed: over all points, after the run
  std::filesystem::path table;
};

/// Checks the first point's config (a bad key fails the sweep before anything runs, as
/// InputError), runs this rank's share, and on rank 0 writes the table. Throws InputError for
/// an unusable sweep, std::runtime_error when the output folder cannot be written.
SweepOutcome run_sweep(const ExperimentKinds& kinds, const SweepSpec& spec, const SweepRunOptions& options,
                       SweepCommunicator& comm);

/// "p000042"
std::string point_name(long index);

}  // namespace mast::experiments
