// ddmesh: parallel loops whose results do not depend on the threads. [0, n) is cut in chunks
// of a fixed length; the threads take chunks, each chunk's results are kept apart and joined in
// chunk order, so the result is the serial loop's (a sum's, the same bits on any thread count).
// On one thread (or in a file compiled without OpenMP) the loops run serially, without
// OpenMP's outlined body (which reads every captured variable through a pointer).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ddmesh {

constexpr int64_t kOrderedChunk = int64_t(1) << 15;  // indices a thread takes at a time

// Calls chunk(begin, end, out) for each chunk [begin, end) of [0, n), kOrderedChunk indices
// long (the last one shorter), on `threads` threads, each chunk appending to its own `out`.
// Returns what they appended, in chunk order: what the calls in order on one thread append.
template <typename T, typename Chunk>
std::vector<T> collect_in_order(size_t n, int threads, Chunk chunk) {
  const int64_t count = int64_t(n), chunks = (count + kOrderedChunk - 1) / kOrderedChunk;
  const auto call = [&](int64_t k, std::vector<T>& out) {
    chunk(size_t(k * kOrderedChunk), size_t(std::min(count, (k + 1) * kOrderedChunk)), out);
  };
  std::vector<T> out;
  if (threads <= 1) {
    for (int64_t k = 0; k < chunks; ++k) call(k, out);
    return out;
  }
  std::vector<std::vector<T>> parts(static_cast<size_t>(chunks));
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int64_t k = 0; k < chunks; ++k) call(k, parts[static_cast<size_t>(k)]);
  size_t total = 0;
  for (const std::vector<T>& p : parts) total += p.size();
  out.reserve(total);
  for (std::vector<T>& p : parts) {
    out.insert(out.end(), p.begin(), p.end());
    std::vector<T>().swap(p);
  }
  return out;
}

// Calls each(i) for every i of [0, n), on `threads` threads: for loops whose iterations write
// only their own places.
template <typename Each>
void for_each_index(size_t n, int threads, Each each) {
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) each(i);
    return;
  }
  const int64_t count = int64_t(n), chunks = (count + kOrderedChunk - 1) / kOrderedChunk;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int64_t k = 0; k < chunks; ++k)
    for (int64_t i = k * kOrderedChunk; i < std::min(count, (k + 1) * kOrderedChunk); ++i)
      each(size_t(i));
}

// Calls part(begin, end) for `threads` contiguous parts [begin, end) of [0, n), each on its own
// thread: for loops over items (a surface's faces) that add to the places of several indices
// (their corners), where each thread adds only to the indices of its part, in the items' order.
// Each index then gets the serial loop's sums, bit for bit, on any number of threads.
template <typename Part>
void for_each_part(size_t n, int threads, Part part) {
  if (threads <= 1) {
    part(size_t(0), n);
    return;
  }
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int t = 0; t < threads; ++t)
    part(n * size_t(t) / size_t(threads), n * size_t(t + 1) / size_t(threads));
}

// The sum of term(i) over [0, n): each chunk's terms added in order, then the chunks' sums in
// order (the same bits on any number of threads). term(i) may also write the places of its own
// index, as for_each_index's iterations do.
template <typename Term>
double sum_in_order(size_t n, int threads, Term term) {
  const int64_t count = int64_t(n), chunks = (count + kOrderedChunk - 1) / kOrderedChunk;
  std::vector<double> sums(static_cast<size_t>(chunks), 0.0);
  const auto sum_chunk = [&](int64_t k) {
    double s = 0;
    for (int64_t i = k * kOrderedChunk; i < std::min(count, (k + 1) * kOrderedChunk); ++i)
      s += term(size_t(i));
    sums[static_cast<size_t>(k)] = s;
  };
  if (threads <= 1) {
    for (int64_t k = 0; k < chunks; ++k) sum_chunk(k);
  } else {
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
    for (int64_t k = 0; k < chunks; ++k) sum_chunk(k);
  }
  double total = 0;
  for (double s : sums) total += s;
  return total;
}

}  // namespace ddmesh
