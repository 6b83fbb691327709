#pragma once
// The sweep's communicator over MPI, for `mpirun -n K mast sweep ...` (Open MPI, Debian's
// libopenmpi-dev). MPI is initialised only when the process was started by an MPI launcher,
// so a plain `mast sweep` needs no MPI runtime at all.
#include <memory>

#include "mast/experiments/sweep/sweep_runner.hpp"

namespace mast::experiments {

/// Was this process started by mpirun / srun (Open MPI, PMIx or PMI environment)?
bool launched_by_mpi();

/// An MPI communicator (MPI_COMM_WORLD) when launched_by_mpi(), else the one-rank default.
std::unique_ptr<SweepCommunicator> make_sweep_communicator();

}  // namespace mast::experiments
