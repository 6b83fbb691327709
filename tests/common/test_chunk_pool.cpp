// ChunkPool: every index once in contiguous chunks, small loops on the calling thread, the
// pool reused across loops, and an exception of a chunk rethrown to the caller.
#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>
#include <vector>

#include "mast/common/chunk_pool.hpp"

using mast::common::ChunkPool;

TEST(ChunkPool, EveryIndexOnceInContiguousChunksAcrossManyLoops) {
  ChunkPool pool(3);
  EXPECT_EQ(pool.threads(), 3);
  for (std::size_t n : {1u, 2u, 3u, 7u, 100u, 1001u}) {
    for (int loop = 0; loop < 50; ++loop) {
      std::vector<int> hits(n, 0);
      pool.for_chunks(n, 1, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) ++hits[i];
      });
      for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i], 1) << "n " << n << " index " << i;
    }
  }
  EXPECT_EQ(ChunkPool::chunk_begin(10, 3, 0), 0u);
  EXPECT_EQ(ChunkPool::chunk_begin(10, 3, 1), 3u);
  EXPECT_EQ(ChunkPool::chunk_begin(10, 3, 2), 6u);
  EXPECT_EQ(ChunkPool::chunk_begin(10, 3, 3), 10u);
}

TEST(ChunkPool, LoopsBelowTheChunkSizeStayOnTheCallingThread) {
  ChunkPool pool(4);
  const auto caller = std::this_thread::get_id();
  bool elsewhere = false;
  pool.for_chunks(99, 100, [&](std::size_t, std::size_t) { elsewhere = std::this_thread::get_id() != caller; });
  EXPECT_FALSE(elsewhere);
  std::vector<std::thread::id> who(4);
  pool.for_chunks(400, 100, [&](std::size_t b, std::size_t) { who[b / 100] = std::this_thread::get_id(); });
  EXPECT_EQ(who[0], caller);
  for (int c = 1; c < 4; ++c) EXPECT_NE(who[static_cast<std::size_t>(c)], caller);
}

TEST(ChunkPool, AnExceptionOfAChunkReachesTheCallerAndThePoolStillWorks) {
  ChunkPool pool(3);
  EXPECT_THROW(pool.for_chunks(30, 1,
                               [](std::size_t b, std::size_t) {
                                 if (b > 0) throw std::invalid_argument("chunk " + std::to_string(b));
                               }),
               std::invalid_argument);
  try {
    pool.for_chunks(30, 1, [](std::size_t b, std::size_t) { throw std::runtime_error(std::to_string(b)); });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "0");  // the lowest chunk's
  }
  int sum = 0;
  pool.for_chunks(1, 1, [&](std::size_t, std::size_t) { sum = 1; });
  EXPECT_EQ(sum, 1);
  EXPECT_EQ(ChunkPool(0).threads(), mast::common::resolve_threads(0));
  EXPECT_GE(mast::common::resolve_threads(0), 1);
}
