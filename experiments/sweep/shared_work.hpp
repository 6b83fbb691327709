#pragma once
// How a distributed run shares its items (sweep points, the vehicles of a batch fit): the items,
// put in a fixed pseudo-random order (by the splitmix64 finaliser of i), are dealt to the ranks
// in turn, so every rank gets n / size of them (give or take one) and a pattern in the item
// order does not land on one rank (a batch's leaders and followers alternate: dealt in id
// order, one of two ranks got every follower and all the fitting); and a
// rank's items that are not yet done run on a pool of threads, each taking the next item as it
// finishes one. Results never depend on the split: every item is committed on its own and the
// tables are gathered in item order afterwards.
#include <cstddef>
#include <functional>
#include <vector>

#include "mast/experiments/sweep/sweep_runner.hpp"

namespace mast::experiments {

/// This rank's items of 0..n-1 (ascending), done or not: what it runs, and what it gathers to
/// rank 0 afterwards (so a rank only reads the records it wrote itself).
std::vector<long> rank_items(long n, const SweepCommunicator& comm);

/// This rank's share of items 0..n-1 (ascending), without those for which `done(i)` is true (committed by
/// an earlier, killed run). `skipped`, when given, counts the share's items that were done.
std::vector<long> rank_share(long n, const SweepCommunicator& comm, const std::function<bool(long)>& done,
                             long* skipped = nullptr);

/// Calls work(k) for k = 0..count-1 on max(1, threads) threads (the calling one among them).
/// The first exception thrown by a call stops the others from taking new items and is rethrown
/// here once every thread has joined.
void run_on_threads(std::size_t count, int threads, const std::function<void(std::size_t)>& work);

}  // namespace mast::experiments
