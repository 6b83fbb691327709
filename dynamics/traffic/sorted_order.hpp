#pragma once
// Vehicle ids sorted by a key that changes little from one graph rebuild to the next (positions
// along or across the road). Sorting the previous step's order again by insertion costs O(n)
// plus the few swaps that overtaking vehicles make, against O(n log n) from scratch.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace mast::dynamics::traffic {

/// Sorts `order` into the ids 0..key.size()-1 by (key[id], id) ascending: a strict total order,
/// so the result does not depend on what `order` held. When it holds a permutation of those ids
/// (e.g. the previous step's result), insertion sort from there, bounded to 8 n moves before
/// falling back to std::sort; otherwise std::sort.
inline void sort_by_key(std::vector<int>& order, const std::vector<double>& key) {
  const std::size_t n = key.size();
  auto less = [&](int a, int b) {
    return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)] ||
           (key[static_cast<std::size_t>(a)] == key[static_cast<std::size_t>(b)] && a < b);
  };
  bool permutation = order.size() == n;
  if (permutation) {
    std::vector<char> seen(n, 0);
    for (int id : order) {
      if (id < 0 || static_cast<std::size_t>(id) >= n || seen[static_cast<std::size_t>(id)]) {
        permutation = false;
        break;
      }
      seen[static_cast<std::size_t>(id)] = 1;
    }
  }
  if (permutation) {
    std::size_t moves = 0;
    for (std::size_t i = 1; i < n && moves <= 8 * n; ++i) {
      const int v = order[i];
      std::size_t j = i;
      for (; j > 0 && less(v, order[j - 1]); --j) order[j] = order[j - 1];
      order[j] = v;
      moves += i - j;
    }
    if (moves <= 8 * n) return;
  }
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), less);
}

}  // namespace mast::dynamics::traffic
