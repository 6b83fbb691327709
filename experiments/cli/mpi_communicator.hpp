#pragma once
// The sweep's communicator and the road segments' link over MPI, for `mpirun -n K mast sweep
// ...` and `mpirun -n K mast traffic-scale ...` (Open MPI, Debian's libopenmpi-dev). MPI is
// initialised only when the process was started by an MPI launcher, so a plain run needs no
// MPI runtime at all.
#include <memory>

#include "mast/dynamics/traffic/lane_less_segments.hpp"
#include "mast/experiments/sweep/sweep_runner.hpp"

namespace mast::experiments {

/// Was this process started by mpirun / srun (Open MPI, PMIx or PMI environment)?
bool launched_by_mpi();

/// An MPI communicator (MPI_COMM_WORLD) when launched_by_mpi(), else the one-rank default.
std::unique_ptr<SweepCommunicator> make_sweep_communicator();

/// The ranks of MPI_COMM_WORLD as road segments in rank order (rank 0 at the back of the road)
/// when launched_by_mpi(), else the whole road on one rank.
std::unique_ptr<dynamics::traffic::SegmentLink> make_segment_link();

}  // namespace mast::experiments
