#include "mast/experiments/cli/mpi_communicator.hpp"

#include <cstdlib>
// The C interface only: Open MPI's deprecated C++ bindings stay out. Every call goes through the
// PMPI_ names of the MPI profiling interface: Debian's sequential MUMPS (linked through Ipopt)
// exports dummy MPI_Init, MPI_Comm_rank and MPI_Finalize, which would otherwise shadow Open MPI's.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <stdexcept>
#include <string>
#include <vector>

namespace mast::experiments {
namespace {

class MpiCommunicator : public SweepCommunicator {
 public:
  MpiCommunicator() {
    int initialised = 0;
    PMPI_Initialized(&initialised);
    if (!initialised && PMPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("PMPI_Init failed");
    PMPI_Initialized(&initialised);
    if (!initialised) throw std::runtime_error("PMPI_Init returned but MPI is not initialised");
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiCommunicator() override { PMPI_Finalize(); }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void barrier() override { PMPI_Barrier(MPI_COMM_WORLD); }
  std::vector<std::string> gather(const std::string& mine) override {
    int length = static_cast<int>(mine.size());
    std::vector<int> lengths(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_));
    PMPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    int total = 0;
    for (int r = 0; r < size_; ++r) offsets[static_cast<std::size_t>(r)] = total, total += lengths[static_cast<std::size_t>(r)];
    std::vector<char> all(static_cast<std::size_t>(rank_ == 0 ? total : 0));
    PMPI_Gatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
    std::vector<std::string> out;
    if (rank_ == 0)
      for (int r = 0; r < size_; ++r)
        out.emplace_back(all.data() + offsets[static_cast<std::size_t>(r)], static_cast<std::size_t>(lengths[static_cast<std::size_t>(r)]));
    return out;
  }

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

std::unique_ptr<SweepCommunicator> make_sweep_communicator() {
  if (launched_by_mpi()) return std::make_unique<MpiCommunicator>();
  return std::make_unique<SweepCommunicator>();
}

}  // namespace mast::experiments
