#include "mast/experiments/sweep/shared_work.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace mast::experiments {

std::vector<long> rank_share(long n, const SweepCommunicator& comm, const std::function<bool(long)>& done,
                             long* skipped) {
  std::vector<long> mine;
  long before = 0;
  for (long i = comm.rank(); i < n; i += comm.size()) {
    if (done(i)) ++before;
    else mine.push_back(i);
  }
  if (skipped != nullptr) *skipped = before;
  return mine;
}

void run_on_threads(std::size_t count, int threads, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr first;
  std::mutex first_mutex;
  auto worker = [&] {
    for (std::size_t k; !stop && (k = next++) < count;) {
      try {
        work(k);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(first_mutex);
        if (!first) first = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t extra = std::min<std::size_t>(count, static_cast<std::size_t>(std::max(1, threads)));
  for (std::size_t t = 1; t < extra; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (first) std::rethrow_exception(first);
}

}  // namespace mast::experiments
