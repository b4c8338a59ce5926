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
// edges, arrays and pairs keyed by their first vertex), on `threads` threads. Returns where
// each key's items begin (key_starts). The counting sort is stable on any number of threads:
// each thread counts its own contiguous part of the items, and its items of a key go after
// those of the parts before it, so each key's items come in the order they had.
template <typename T, typename Key, typename Less = std::less<>>
std::vector<uint32_t> bucket_sort(std::vector<T>& items, size_t key_count, Key key, Less less = {},
                                  int threads = 1) {
  const size_t parts = threads > 1 && items.size() >= size_t(kOrderedChunk) ? size_t(threads) : 1;
  std::vector<T> sorted(items.size());
  std::vector<uint32_t> start;
  if (parts == 1) {
    start = key_starts(items, key_count, key);
    std::vector<uint32_t> next(start.begin(), start.end() - 1);
    for (const T& x : items) sorted[next[key(x)]++] = x;
  } else {
    const auto part_begin = [&](size_t p) { return items.size() * p / parts; };
    std::vector<std::vector<uint32_t>> next(parts);  // each part's counts, then its places
#pragma omp parallel for num_threads(threads) schedule(static, 1)
    for (int64_t p = 0; p < int64_t(parts); ++p) {
      next[p].assign(key_count, 0);
      for (size_t i = part_begin(p); i < part_begin(p + 1); ++i) ++next[p][key(items[i])];
    }
    start.assign(key_count + 1, 0);
    for (size_t k = 0, at = 0; k < key_count; ++k) {
      start[k] = uint32_t(at);
      for (size_t p = 0; p < parts; ++p) {
        const uint32_t count = next[p][k];
        next[p][k] = uint32_t(at);
        at += count;
      }
    }
    start[key_count] = uint32_t(items.size());
#pragma omp parallel for num_threads(threads) schedule(static, 1)
    for (int64_t p = 0; p < int64_t(parts); ++p)
      for (size_t i = part_begin(p); i < part_begin(p + 1); ++i)
        sorted[next[p][key(items[i])]++] = items[i];
  }
  sort_each_key(sorted.begin(), start, less, threads);
  items = std::move(sorted);
  return start;
}

}  // namespace ddmesh
