#pragma once
// Segment links between threads of one process (lane_less_segments.hpp's SegmentLink), so the
// road-segment simulation is tested without an MPI launcher: every call meets the other ranks
// at a barrier, as an MPI collective would.
#include <algorithm>
#include <barrier>
#include <functional>
#include <thread>
#include <vector>

#include "mast/dynamics/traffic/lane_less_segments.hpp"

namespace mast::testing {

class ThreadSegmentLinks {
 public:
  explicit ThreadSegmentLinks(int ranks)
      : ranks_(ranks), barrier_(ranks), back_(static_cast<std::size_t>(ranks)), front_(static_cast<std::size_t>(ranks)) {}

  class Link : public dynamics::traffic::SegmentLink {
   public:
    Link(ThreadSegmentLinks& shared, int rank) : s_(shared), rank_(rank) {}
    int rank() const override { return rank_; }
    int ranks() const override { return s_.ranks_; }
    void exchange(const std::vector<double>& to_back, const std::vector<double>& to_front,
                  std::vector<double>& from_back, std::vector<double>& from_front) override {
      s_.back_[slot()] = to_back;
      s_.front_[slot()] = to_front;
      s_.barrier_.arrive_and_wait();
      from_back = rank_ > 0 ? s_.front_[slot() - 1] : std::vector<double>{};
      from_front = rank_ + 1 < s_.ranks_ ? s_.back_[slot() + 1] : std::vector<double>{};
      s_.barrier_.arrive_and_wait();
    }
    void max_all(std::vector<double>& values) override {
      s_.back_[slot()] = values;
      s_.barrier_.arrive_and_wait();
      for (const auto& other : s_.back_)
        for (std::size_t k = 0; k < values.size(); ++k) values[k] = std::max(values[k], other[k]);
      s_.barrier_.arrive_and_wait();
    }
    std::vector<std::vector<double>> gather(const std::vector<double>& mine) override {
      s_.back_[slot()] = mine;
      s_.barrier_.arrive_and_wait();
      std::vector<std::vector<double>> all;
      if (rank_ == 0) all = s_.back_;
      s_.barrier_.arrive_and_wait();
      return all;
    }

   private:
    std::size_t slot() const { return static_cast<std::size_t>(rank_); }
    ThreadSegmentLinks& s_;
    int rank_;
  };

  /// Runs body(link) on one thread per rank and waits for all.
  void run(const std::function<void(Link&)>& body) {
    std::vector<Link> links;
    for (int r = 0; r < ranks_; ++r) links.emplace_back(*this, r);
    std::vector<std::thread> threads;
    for (auto& link : links) threads.emplace_back([&body, &link] { body(link); });
    for (auto& t : threads) t.join();
  }

 private:
  int ranks_;
  std::barrier<> barrier_;
  std::vector<std::vector<double>> back_, front_;
};

}  // namespace mast::testing
