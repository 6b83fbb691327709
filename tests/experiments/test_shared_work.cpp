// How a distributed run deals its items to the ranks (experiments/sweep/shared_work.hpp): every
// item to exactly one rank, n / size each give or take one, items already done left out, and a
// pattern in the item order (a batch's leaders and followers alternate) spread over the ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "mast/experiments/sweep/shared_work.hpp"

namespace {

class FixedRank : public mast::experiments::SweepCommunicator {
 public:
  FixedRank(int rank, int size) : rank_(rank), size_(size) {}
  int rank() const override { return rank_; }
  int size() const override { return size_; }

 private:
  int rank_, size_;
};

}  // namespace

TEST(RankShare, EveryItemOnceEvenSharesAscending) {
  for (long n : {0L, 1L, 5L, 2000L}) {
    for (int size : {1, 2, 3, 7}) {
      std::set<long> seen;
      for (int r = 0; r < size; ++r) {
        const auto mine = mast::experiments::rank_share(n, FixedRank(r, size), [](long) { return false; });
        EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
        EXPECT_GE(static_cast<long>(mine.size()), n / size) << "n " << n << " size " << size << " rank " << r;
        EXPECT_LE(static_cast<long>(mine.size()), n / size + 1) << "n " << n << " size " << size << " rank " << r;
        for (long i : mine) EXPECT_TRUE(seen.insert(i).second) << "item " << i << " twice";
        EXPECT_EQ(mine, mast::experiments::rank_items(n, FixedRank(r, size)));  // what the rank gathers
      }
      EXPECT_EQ(static_cast<long>(seen.size()), n);
    }
  }
}

TEST(RankShare, AlternatingCostsAreSpreadAndDoneItemsCounted) {
  // 1,000 leaders (even ids, quick) and 1,000 followers (odd ids, fitted): each of 2 ranks gets
  // about half of the followers, where a deal in id order gave one rank all of them.
  long followers[2] = {0, 0}, done_before[2] = {0, 0};
  for (int r = 0; r < 2; ++r) {
    const auto mine = mast::experiments::rank_share(2000, FixedRank(r, 2), [](long i) { return i % 10 == 0; }, &done_before[r]);
    for (long i : mine) {
      EXPECT_NE(i % 10, 0) << "item " << i << " was done";
      followers[r] += i % 2;
    }
    // The rank's items are its share and the done items it dealt itself, nothing of the other's.
    const auto items = mast::experiments::rank_items(2000, FixedRank(r, 2));
    EXPECT_EQ(static_cast<long>(items.size()), static_cast<long>(mine.size()) + done_before[r]);
    EXPECT_TRUE(std::includes(items.begin(), items.end(), mine.begin(), mine.end()));
  }
  EXPECT_EQ(done_before[0] + done_before[1], 200);
  for (int r = 0; r < 2; ++r) {
    EXPECT_GT(followers[r], 450) << "rank " << r;
    EXPECT_LT(followers[r], 550) << "rank " << r;
  }
  EXPECT_EQ(followers[0] + followers[1], 1000);
}
