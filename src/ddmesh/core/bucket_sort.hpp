// ddmesh: sorting by a small integer key first. The surface's edge and corner lists are keyed
// by a vertex, and a vertex has a handful of them: a counting sort by the vertex, then a
// comparison sort of each vertex's few items, is O(n + keys) where std::sort is O(n log n)
// (at 0.34 M cells it was 5-6 ms for each of the frame's edge lists).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "ddmesh/core/chunked.hpp"

namespace ddmesh {

// Where each key's items begin once `items` are sorted by key(item), each key below key_count:
// key_count + 1 offsets, the last one items.size() (a counting sort's first pass).
template <typename T, typename Key>
std::vector<uint32_t> key_starts(const std::vector<T>& items, size_t key_count, Key key) {
  std::vector<uint32_t> start(key_count + 1, 0);
  for (const T& x : items) ++start[key(x) + 1];
  for (size_t k = 0; k < key_count; ++k) start[k + 1] += start[k];
  return start;
}

// Sorts by `less` each key's run of the range at `first`, the runs at key_starts' offsets, the
// keys on `threads` threads.
template <typename It, typename Less>
void sort_each_key(It first, const std::vector<uint32_t>& start, Less less, int threads = 1) {
  for_each_index(start.size() - 1, threads, [&](size_t k) {
    if (start[k + 1] - start[k] > 1) std::sort(first + start[k], first + start[k + 1], less);
  });
}

// Sorts `items` by key(item) (each below key_count), the items of one key by `less`: the order
// of std::sort(items, less) when `less` orders by the key first (as std::less does for the
// edges, arrays and pairs keyed by their first vertex), each key's items sorted on `threads`
// threads. Returns where each key's items begin (key_starts).
template <typename T, typename Key, typename Less = std::less<>>
std::vector<uint32_t> bucket_sort(std::vector<T>& items, size_t key_count, Key key, Less less = {},
                                  int threads = 1) {
  std::vector<uint32_t> start = key_starts(items, key_count, key);
  std::vector<T> sorted(items.size());
  std::vector<uint32_t> next(start.begin(), start.end() - 1);
  for (const T& x : items) sorted[next[key(x)]++] = x;
  sort_each_key(sorted.begin(), start, less, threads);
  items = std::move(sorted);
  return start;
}

}  // namespace ddmesh
