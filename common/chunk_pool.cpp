#include "mast/common/chunk_pool.hpp"

#include <algorithm>

namespace mast::common {

int resolve_threads(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ChunkPool::ChunkPool(int threads) {
  const int n = resolve_threads(threads);
  errors_.resize(static_cast<std::size_t>(n));
  for (int k = 1; k < n; ++k) workers_.emplace_back([this, k] { work(k); });
}

ChunkPool::~ChunkPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

std::size_t ChunkPool::chunk_begin(std::size_t n, int chunks, int c) {
  return n * static_cast<std::size_t>(c) / static_cast<std::size_t>(chunks);
}

void ChunkPool::work(int index) {
  long seen = 0;
  for (;;) {
    std::unique_lock lock(mutex_);
    start_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    if (index >= chunks_) continue;  // this loop has fewer chunks than threads
    const std::size_t n = n_;
    const int chunks = chunks_;
    const auto* body = body_;
    lock.unlock();
    try {
      (*body)(chunk_begin(n, chunks, index), chunk_begin(n, chunks, index + 1));
    } catch (...) {
      errors_[static_cast<std::size_t>(index)] = std::current_exception();
    }
    lock.lock();
    if (--pending_ == 0) done_.notify_one();
  }
}

void ChunkPool::for_chunks(std::size_t n, std::size_t min_chunk,
                           const std::function<void(std::size_t, std::size_t)>& body) {
  if (n == 0) return;
  const std::size_t useful = (n + std::max<std::size_t>(1, min_chunk) - 1) / std::max<std::size_t>(1, min_chunk);
  const int chunks = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads()), useful));
  if (chunks <= 1) {
    body(0, n);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    n_ = n;
    chunks_ = chunks;
    pending_ = chunks - 1;
    body_ = &body;
    std::fill(errors_.begin(), errors_.end(), nullptr);
    ++generation_;
  }
  start_.notify_all();
  try {
    body(0, chunk_begin(n, chunks, 1));
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  body_ = nullptr;
  for (const std::exception_ptr& e : errors_)
    if (e) std::rethrow_exception(e);
}

}  // namespace mast::common
