#pragma once
// A fixed pool of threads that runs one loop over [0, n) split into contiguous chunks, one per
// thread, the calling thread taking the first. Made for loops whose iterations write only
// their own preallocated slots (one driver's cone lists, one vehicle's rows of a state
// derivative): the result then does not depend on the number of threads, bit for bit, because
// no value is combined across chunks. The pool is reused from call to call (a simulation calls
// it several times per step), so its threads are started once.
//
// threads(): the pool's size; threads = 0 asks for std::thread::hardware_concurrency().
// for_chunks(n, min_chunk, body) runs body(begin, end) on min(threads, ceil(n / min_chunk))
// chunks, so small loops stay on the calling thread. An exception from a chunk is rethrown
// after every chunk has finished (the one of the lowest chunk when several throw). Not
// reentrant: one loop at a time, from one thread.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mast::common {

/// The number of threads `threads` stands for: itself when > 0, the number of cores for 0.
int resolve_threads(int threads);

class ChunkPool {
 public:
  explicit ChunkPool(int threads = 0);
  ~ChunkPool();
  ChunkPool(const ChunkPool&) = delete;
  ChunkPool& operator=(const ChunkPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Chunk c of `chunks` over [0, n): [c n / chunks, (c + 1) n / chunks).
  static std::size_t chunk_begin(std::size_t n, int chunks, int c);

  void for_chunks(std::size_t n, std::size_t min_chunk,
                  const std::function<void(std::size_t begin, std::size_t end)>& body);

 private:
  void work(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  long generation_ = 0;  // one per loop
  bool stop_ = false;
  int chunks_ = 0, pending_ = 0;
  std::size_t n_ = 0;
  const std::function<void(std::size_t, std::size_t)>* body_ = nullptr;
  std::vector<std::exception_ptr> errors_;  // per chunk
};

}  // namespace mast::common
