#include "ddmesh/remesh/canonical.hpp"

#include <algorithm>
#include <stdexcept>

#include "ddmesh/core/bucket_sort.hpp"

namespace ddmesh {

void canonical_rotation(std::array<uint32_t, 4>& cell, std::array<int32_t, 4>& neighbors) {
  // Selection sort by swaps, counting them: the parity of the sorting permutation.
  std::array<int, 4> at{0, 1, 2, 3};
  bool odd = false;
  for (int i = 0; i < 3; ++i) {
    int lowest = i;
    for (int j = i + 1; j < 4; ++j)
      if (cell[at[j]] < cell[at[lowest]]) lowest = j;
    if (lowest != i) {
      std::swap(at[i], at[lowest]);
      odd = !odd;
    }
  }
  if (odd) std::swap(at[2], at[3]);  // an even permutation keeps the orientation
  const std::array<uint32_t, 4> c = cell;
  const std::array<int32_t, 4> n = neighbors;
  for (int i = 0; i < 4; ++i) {
    cell[i] = c[at[i]];
    neighbors[i] = n[at[i]];
  }
}

std::vector<int32_t> canonicalize(TetMesh& mesh, size_t vertices) {
  if (!mesh.labels.empty()) throw std::logic_error("canonicalize: the mesh is labeled");
  const size_t n = mesh.size();
  for (size_t c = 0; c < n; ++c) canonical_rotation(mesh.cells[c], mesh.neighbors[c]);
  // Counting sort by lowest vertex, then each vertex's few cells sorted by the rest
  // (bucket_sort's, over the cells' indices: no copy of the cells at the rebuild's peak).
  const auto& cells = mesh.cells;
  const std::vector<uint32_t> start =
      key_starts(cells, vertices, [](const std::array<uint32_t, 4>& t) { return t[0]; });
  std::vector<int32_t> order(n);  // order[k]: the cell at place k
  {
    std::vector<uint32_t> next(start.begin(), start.end() - 1);
    for (size_t c = 0; c < n; ++c) order[next[cells[c][0]]++] = int32_t(c);
  }
  sort_each_key(order.begin(), start, [&](int32_t a, int32_t b) {
    return sorted_tuple(cells[a]) < sorted_tuple(cells[b]);
  });
  std::vector<int32_t> place(n);
  for (size_t k = 0; k < n; ++k) place[order[k]] = int32_t(k);
  // In place, without copies of the arrays (a rebuild's peak of memory is here): the
  // neighbors renamed, then both arrays permuted cycle by cycle (cell order[k] to place k).
  for (auto& t : mesh.neighbors)
    for (int32_t& m : t) m = m < 0 ? -1 : place[m];
  std::vector<bool> done(n, false);
  for (size_t k = 0; k < n; ++k) {
    if (done[k]) continue;
    const std::array<uint32_t, 4> first_cell = mesh.cells[k];
    const std::array<int32_t, 4> first_neighbors = mesh.neighbors[k];
    size_t at = k;  // place `at` takes the cell order[at], until the cycle comes back to k
    for (; size_t(order[at]) != k; at = size_t(order[at])) {
      mesh.cells[at] = mesh.cells[order[at]];
      mesh.neighbors[at] = mesh.neighbors[order[at]];
      done[at] = true;
    }
    mesh.cells[at] = first_cell;
    mesh.neighbors[at] = first_neighbors;
    done[at] = true;
  }
  return place;
}

}  // namespace ddmesh
