#include "ddmesh/remesh/splice.hpp"

#include <algorithm>
#include <numeric>

#include "ddmesh/core/assert.hpp"
#include "ddmesh/core/bucket_sort.hpp"
#include "ddmesh/core/stopwatch.hpp"
#include "ddmesh/remesh/canonical.hpp"

namespace ddmesh {

namespace {

using Cell = std::array<uint32_t, 4>;
using Tuple = std::array<uint32_t, 4>;

// The cavity's cells canonically rotated, in the order of their sorted vertices.
struct SortedCavity {
  std::vector<Cell> cells;
  std::vector<std::array<int32_t, 4>> refs;  // as CavityCells', -2 - k naming sorted cell k
  std::vector<Tuple> tuples;                 // sorted vertices, increasing
  std::vector<int32_t> rank;                 // the place of CavityCells' cell k among them
};

SortedCavity sort_cavity(CavityCells cavity, size_t points) {
  const size_t n = cavity.cells.size();
  for (size_t k = 0; k < n; ++k) canonical_rotation(cavity.cells[k], cavity.refs[k]);
  struct Keyed {
    Tuple tuple;
    int32_t k;
  };
  std::vector<Keyed> by_tuple(n);
  for (size_t k = 0; k < n; ++k) by_tuple[k] = {sorted_tuple(cavity.cells[k]), int32_t(k)};
  bucket_sort(
      by_tuple, points, [](const Keyed& x) { return x.tuple[0]; },
      [](const Keyed& x, const Keyed& y) { return x.tuple < y.tuple; });
  SortedCavity out;
  out.rank.resize(n);
  for (size_t k = 0; k < n; ++k) out.rank[by_tuple[k].k] = int32_t(k);
  out.cells.resize(n);
  out.refs.resize(n);
  out.tuples.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const int32_t from = by_tuple[k].k;
    out.cells[k] = cavity.cells[from];
    out.tuples[k] = by_tuple[k].tuple;
    for (int j = 0; j < 4; ++j) {
      const int32_t r = cavity.refs[from][j];
      out.refs[k][j] = r <= -2 ? -2 - out.rank[-2 - r] : r;
    }
  }
  return out;
}

// What placing the cells reads.
struct Splice {
  const TetMesh& old;
  const std::vector<int32_t>& new_index;
  const std::vector<uint8_t>& dead;
  const std::vector<int32_t>& dead_list;
  int threads;

  // Old cell c over this frame's points.
  Cell mapped(size_t c) const {
    const Cell& o = old.cells[c];
    Cell m;
    for (int i = 0; i < 4; ++i) {
      DDMESH_ASSERT(new_index[o[i]] >= 0);  // a kept cell lost no vertex
      m[i] = uint32_t(new_index[o[i]]);
    }
    return m;
  }
  bool place_cells(const SortedCavity& cavity, TetMesh& mesh, std::vector<int32_t>& old_place,
                   std::vector<int32_t>& cavity_place) const;
};

// Places the kept cells (mapped to this frame's points) and the cavity's, each cavity cell
// before the first greater kept cell: old_place and cavity_place, and mesh.cells. In chunks of
// old cells over the threads: a chunk starts after the kept cells before it and the cavity
// cells below the last of them. Returns whether the kept cells were in canonical order; if not,
// the places are any, for canonicalize.
bool Splice::place_cells(const SortedCavity& cavity, TetMesh& mesh, std::vector<int32_t>& old_place,
                         std::vector<int32_t>& cavity_place) const {
  const size_t n_cavity = cavity.cells.size();
  const auto place_cavity = [&](size_t k, size_t& placed) {
    cavity_place[k] = int32_t(placed);
    mesh.cells[placed++] = cavity.cells[k];
  };
  constexpr size_t kChunk = 1 << 15;
  const size_t chunks = (old.size() + kChunk - 1) / kChunk;
  std::vector<size_t> first_place(chunks + 1, 0), first_cavity(chunks + 1, 0);
  for (int32_t d : dead_list) ++first_place[d / kChunk + 1];  // the dead cells of each chunk
  std::vector<Tuple> last_before(chunks + 1);                 // last kept tuple before
  for (size_t q = 0; q < chunks; ++q) {
    const size_t begin = q * kChunk, end = std::min(old.size(), begin + kChunk);
    const size_t kept = end - begin - first_place[q + 1];
    first_place[q + 1] = first_place[q] + kept;
    last_before[q + 1] = last_before[q];
    first_cavity[q + 1] = first_cavity[q];
    for (size_t c = end; kept && c-- > begin;)
      if (!dead[c]) {
        last_before[q + 1] = sorted_tuple(mapped(c));
        first_cavity[q + 1] = size_t(
            std::lower_bound(cavity.tuples.begin(), cavity.tuples.end(), last_before[q + 1]) -
            cavity.tuples.begin());
        break;
      }
  }
  std::vector<uint8_t> in_order(chunks, 1);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (size_t q = 0; q < chunks; ++q) {
    size_t k = first_cavity[q], placed = first_place[q] + first_cavity[q];
    Tuple last = last_before[q];
    const size_t end = std::min(old.size(), (q + 1) * kChunk);
    for (size_t c = q * kChunk; c < end; ++c) {
      if (dead[c]) continue;
      const Cell m = mapped(c);
      const Tuple t = sorted_tuple(m);
      if (!(m[0] < m[1] && m[1] < std::min(m[2], m[3]) && last < t)) in_order[q] = 0;
      last = t;
      // (bounded for an old mesh out of order)
      for (; k < first_cavity[q + 1] && cavity.tuples[k] < t; ++k) place_cavity(k, placed);
      old_place[c] = int32_t(placed);
      mesh.cells[placed++] = m;
    }
  }
  for (size_t k = first_cavity[chunks], placed = first_place[chunks] + k; k < n_cavity; ++k)
    place_cavity(k, placed);  // the cavity cells above every kept one
  if (std::count(in_order.begin(), in_order.end(), 0) == 0) return true;
  size_t placed = 0;  // the places above assumed the order: any places
  for (size_t c = 0; c < old.size(); ++c)
    if (!dead[c]) old_place[c] = int32_t(placed), mesh.cells[placed++] = mapped(c);
  for (size_t k = 0; k < n_cavity; ++k) place_cavity(k, placed);
  return false;
}

}  // namespace

Tetrahedralization splice_cavity(const TetMesh& old_mesh, const std::vector<int32_t>& new_index,
                                 size_t points, const std::vector<uint8_t>& dead,
                                 const std::vector<int32_t>& dead_list, CavityCells cavity_cells,
                                 const std::vector<CavityLink>& links, int threads) {
  Stopwatch clock;
  Tetrahedralization out;
  out.kept.resize(points);
  std::iota(out.kept.begin(), out.kept.end(), 0u);
  const SortedCavity cavity = sort_cavity(std::move(cavity_cells), points);
  const size_t n_cavity = cavity.cells.size();
  TetMesh& mesh = out.mesh;
  mesh.cells.resize(old_mesh.size() - dead_list.size() + n_cavity);
  mesh.neighbors.resize(mesh.cells.size());
  std::vector<int32_t> old_place(old_mesh.size(), -1), cavity_place(n_cavity, -1);
  const Splice splice{old_mesh, new_index, dead, dead_list, std::max(1, threads)};
  const bool canonical = splice.place_cells(cavity, mesh, old_place, cavity_place);
  // The neighbors, now that every cell has its place.
#pragma omp parallel for num_threads(splice.threads) schedule(static)
  for (size_t c = 0; c < old_mesh.size(); ++c) {
    if (dead[c]) continue;
    auto& to = mesh.neighbors[old_place[c]];
    for (int j = 0; j < 4; ++j) {
      const int32_t u = old_mesh.neighbors[c][j];
      to[j] = u < 0 ? -1 : old_place[u];  // -1 for the cavity: set below
    }
  }
  for (const CavityLink& l : links) {
    DDMESH_ASSERT(!dead[l.kept] && old_place[l.kept] >= 0);
    mesh.neighbors[old_place[l.kept]][l.face] = cavity_place[cavity.rank[l.cavity]];
  }
  for (size_t q = 0; q < n_cavity; ++q)
    for (int j = 0; j < 4; ++j) {
      const int32_t r = cavity.refs[q][j];
      DDMESH_ASSERT(r < 0 || (!dead[r] && old_place[r] >= 0));
      mesh.neighbors[cavity_place[q]][j] = r == -1  ? -1
                                           : r >= 0 ? old_place[r]
                                                    : cavity_place[-2 - r];
    }
  out.parts.splice = clock.lap();
  if (!canonical) canonicalize(mesh, points);
  out.parts.canonical = clock.lap();
  return out;
}

}  // namespace ddmesh
