#include "mast/experiments/cli/mpi_communicator.hpp"

#include <cstdlib>
// The C interface only: Open MPI's deprecated C++ bindings stay out. Every call goes through the
// PMPI_ names of the MPI profiling interface: Debian's sequential MUMPS (linked through Ipopt)
// exports dummy MPI_Init, MPI_Comm_rank and MPI_Finalize, which would otherwise shadow Open MPI's.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace mast::experiments {
namespace {

/// MPI initialised for the object's life: finalised by its destructor when it started MPI, left
/// running when MPI was already up (a host program's, or another session's).
class MpiSession {
 public:
  MpiSession() {
    int initialised = 0;
    PMPI_Initialized(&initialised);
    if (!initialised) {
      if (PMPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw std::runtime_error("PMPI_Init failed");
      started_ = true;
    }
    PMPI_Initialized(&initialised);
    if (!initialised) throw std::runtime_error("PMPI_Init returned but MPI is not initialised");
    PMPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    PMPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() {
    if (started_) PMPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

 protected:
  int rank_ = 0, size_ = 1;

 private:
  bool started_ = false;
};

/// A gather of variable lengths: every rank's vector of T on rank 0 (empty elsewhere).
/// MPI counts are ints: every rank learns every length, so all of them refuse a gather that
/// would overflow one, alike.
template <class T>
std::vector<std::vector<T>> gather_vectors(const std::vector<T>& mine, MPI_Datatype type, int rank, int size) {
  long long length = static_cast<long long>(mine.size());
  std::vector<long long> all_lengths(static_cast<std::size_t>(size));
  PMPI_Allgather(&length, 1, MPI_LONG_LONG, all_lengths.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD);
  long long sum = 0;
  for (long long l : all_lengths) sum += l;
  if (sum > std::numeric_limits<int>::max())
    throw std::length_error("MPI gather of " + std::to_string(sum) + " elements: more than an int counts");
  std::vector<int> lengths(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size));
  int total = 0;
  for (int r = 0; r < size; ++r) {
    lengths[static_cast<std::size_t>(r)] = static_cast<int>(all_lengths[static_cast<std::size_t>(r)]);
    offsets[static_cast<std::size_t>(r)] = total, total += lengths[static_cast<std::size_t>(r)];
  }
  std::vector<T> all(static_cast<std::size_t>(rank == 0 ? total : 0));
  PMPI_Gatherv(mine.data(), lengths[static_cast<std::size_t>(rank)], type, all.data(), lengths.data(), offsets.data(), type, 0,
               MPI_COMM_WORLD);
  std::vector<std::vector<T>> out;
  if (rank == 0)
    for (int r = 0; r < size; ++r) {
      const auto begin = all.begin() + offsets[static_cast<std::size_t>(r)];
      out.emplace_back(begin, begin + lengths[static_cast<std::size_t>(r)]);
    }
  return out;
}

class MpiCommunicator : public SweepCommunicator, private MpiSession {
 public:
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void barrier() override { PMPI_Barrier(MPI_COMM_WORLD); }
  std::vector<std::string> gather(const std::string& mine) override {
    std::vector<std::string> out;
    for (const auto& part : gather_vectors(std::vector<char>(mine.begin(), mine.end()), MPI_CHAR, rank_, size_))
      out.emplace_back(part.begin(), part.end());
    return out;
  }
};

/// Neighbour exchanges by point-to-point messages (the size from a probe), reductions and
/// gathers over MPI_COMM_WORLD.
class MpiSegmentLink : public dynamics::traffic::SegmentLink, private MpiSession {
 public:
  int rank() const override { return rank_; }
  int ranks() const override { return size_; }
  void exchange(const std::vector<double>& to_back, const std::vector<double>& to_front,
                std::vector<double>& from_back, std::vector<double>& from_front) override {
    constexpr int kBackward = 1, kForward = 2;  // tags: the direction a message travels
    const int back = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
    const int front = rank_ + 1 < size_ ? rank_ + 1 : MPI_PROC_NULL;
    for (const auto* v : {&to_back, &to_front})
      if (v->size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw std::length_error("MPI message of " + std::to_string(v->size()) + " values: more than an int counts");
    MPI_Request sent[2];
    PMPI_Isend(to_back.data(), static_cast<int>(to_back.size()), MPI_DOUBLE, back, kBackward, MPI_COMM_WORLD, &sent[0]);
    PMPI_Isend(to_front.data(), static_cast<int>(to_front.size()), MPI_DOUBLE, front, kForward, MPI_COMM_WORLD, &sent[1]);
    receive(back, kForward, from_back);
    receive(front, kBackward, from_front);
    PMPI_Waitall(2, sent, MPI_STATUSES_IGNORE);
  }
  void max_all(std::vector<double>& values) override {
    PMPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  }
  std::vector<std::vector<double>> gather(const std::vector<double>& mine) override {
    return gather_vectors(mine, MPI_DOUBLE, rank_, size_);
  }

 private:
  static void receive(int from, int tag, std::vector<double>& out) {
    out.clear();
    if (from == MPI_PROC_NULL) return;
    MPI_Status status;
    PMPI_Probe(from, tag, MPI_COMM_WORLD, &status);
    int count = 0;
    PMPI_Get_count(&status, MPI_DOUBLE, &count);
    out.resize(static_cast<std::size_t>(count));
    PMPI_Recv(out.data(), count, MPI_DOUBLE, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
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

std::unique_ptr<dynamics::traffic::SegmentLink> make_segment_link() {
  if (launched_by_mpi()) return std::make_unique<MpiSegmentLink>();
  return std::make_unique<dynamics::traffic::WholeRoad>();
}

}  // namespace mast::experiments
