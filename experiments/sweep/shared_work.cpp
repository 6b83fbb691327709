#include "mast/experiments/sweep/shared_work.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>

#include "mast/common/splitmix.hpp"

namespace mast::experiments {

std::vector<long> rank_items(long n, const SweepCommunicator& comm) {
  std::vector<long> order(static_cast<std::size_t>(std::max(0L, n)));
  std::iota(order.begin(), order.end(), 0L);
  if (comm.size() > 1) {
    std::sort(order.begin(), order.end(), [](long a, long b) {
      const auto ha = common::splitmix64(static_cast<std::uint64_t>(a)), hb = common::splitmix64(static_cast<std::uint64_t>(b));
      return ha != hb ? ha < hb : a < b;
    });
  }
  std::vector<long> mine;
  for (std::size_t j = static_cast<std::size_t>(comm.rank()); j < order.size(); j += static_cast<std::size_t>(comm.size()))
    mine.push_back(order[j]);
  std::sort(mine.begin(), mine.end());
  return mine;
}

std::vector<long> rank_share(long n, const SweepCommunicator& comm, const std::function<bool(long)>& done,
                             long* skipped) {
  std::vector<long> mine;
  long before = 0;
  for (long i : rank_items(n, comm)) {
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
