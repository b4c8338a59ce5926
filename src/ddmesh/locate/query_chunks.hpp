// ddmesh: the parallel loop of the locators over their queries, with the work counters
// (LocateCounters) that its threads add up.
#pragma once

#include <algorithm>
#include <cstdint>

#include "ddmesh/locate/locator.hpp"

namespace ddmesh {

constexpr int64_t kQueryChunk = 4096;  // queries a thread takes at a time

// Calls chunk(begin, end, local) for each chunk [begin, end) of [0, n), kQueryChunk
// indices long (the last one shorter), on `threads` threads, each taking the next chunk
// when it is free. local is the calling thread's own LocateCounters; all of them are added
// into `counters` at the end, so the sums do not depend on the threads.
// One reduction variable per counter: a user-declared reduction over LocateCounters (as an
// omp critical section) takes a lock in LLVM's OpenMP runtime, which TSan with Archer
// reports as a double lock (scripts/tsan.sh).
template <class Chunk>
void for_each_query_chunk(int64_t n, int threads, LocateCounters& counters, Chunk&& chunk) {
  uint64_t tests = 0, steps = 0, outside = 0, by_region = 0;
#pragma omp parallel num_threads(threads) reduction(+ : tests, steps, outside, by_region)
  {
    LocateCounters local;
#pragma omp for schedule(dynamic, 1)
    for (int64_t begin = 0; begin < n; begin += kQueryChunk)
      chunk(begin, std::min(n, begin + kQueryChunk), local);
    tests += local.inside_tests;
    steps += local.walk_steps;
    outside += local.outside;
    by_region += local.by_region;
  }
  counters.inside_tests += tests;
  counters.walk_steps += steps;
  counters.outside += outside;
  counters.by_region += by_region;
}

}  // namespace ddmesh
