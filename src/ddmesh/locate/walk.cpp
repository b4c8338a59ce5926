#include "ddmesh/locate/walk.hpp"

#include <algorithm>
#include <cmath>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/locate/interleaved_walk.hpp"

namespace ddmesh {

WalkLocator::WalkLocator(Start start, double density) : start_(start), density_(density) {
  if (!(density > 0) || !std::isfinite(density))
    throw InputError("the walk's grid density must be a positive number");
}

WalkResult visibility_walk(const std::vector<Vec3>& P, const TetMesh& mesh, Vec3 q, int32_t cell,
                           LocateCounters& counters) {
  int32_t from = -1;
  // Every step crosses a face toward the query, so a walk in a Delaunay mesh never revisits
  // a cell; the bound only guards against a mesh that is not Delaunay.
  for (size_t visited = 0; visited <= mesh.size(); ++visited) {
    ++counters.inside_tests;
    const auto& v = mesh.cells[cell];
    const auto& nb = mesh.neighbors[cell];
    const int exit = walk::exit_face({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, nb, from, q);
    if (exit < 0) return {cell, cell};
    if (nb[exit] < 0) return {-1, cell};  // beyond a hull face: outside the convex hull
    from = cell;
    cell = nb[exit];
    ++counters.walk_steps;
  }
  // Not reached on a Delaunay mesh; answer by testing every cell.
  for (size_t c = 0; c < mesh.size(); ++c) {
    const auto& v = mesh.cells[c];
    ++counters.inside_tests;
    if (tetrahedron_contains({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, q))
      return {int32_t(c), int32_t(c)};
  }
  return {-1, cell};
}

void WalkLocator::build(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads) {
  positions_ = &positions;
  mesh_ = &mesh;
  const int64_t n = int64_t(mesh.size());
  seeds_.clear();
  vertex_cell_.clear();
  if (n == 0) return;
  if (start_ == Start::kLagrangian) {
    vertex_cell_.assign(positions.size(), -1);
    for (int64_t c = 0; c < n; ++c)
      for (uint32_t v : mesh.cells[c]) vertex_cell_[v] = int32_t(c);
  }

  grid_ = UniformGrid::around(positions, density_ * double(n));
  check_locator_memory(double(grid_.cell_count()) * sizeof(int32_t),
                       "the walk's seed grid of " + std::to_string(grid_.cell_count()) + " cells");
  // Seed each grid cell with the mesh cell containing its center, walking from the seed of
  // the grid cell before it: first down the x = 0 column of every row, then along the rows
  // in parallel, kLanes rows at a time with their walks interleaved (see locate_all). Each
  // walk is short, as consecutive centers are one grid cell apart.
  const auto& res = grid_.res;
  seeds_.assign(size_t(grid_.cell_count()), 0);
  LocateCounters ignored;
  int32_t at = 0;
  for (int64_t z = 0; z < res[2]; ++z)
    for (int64_t y = 0; y < res[1]; ++y)
      seeds_[grid_.index(0, y, z)] = at =
          visibility_walk(positions, mesh, grid_.center(0, y, z), at, ignored).last;
  const int64_t rows = res[1] * res[2];
  if (res[0] == 1) return;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int64_t first = 0; first < rows; first += walk::kLanes) {
    LocateCounters c;
    std::array<int64_t, walk::kLanes> x{}, y{}, z{};
    // Lane k seeds row first + k from x = 1 on, each walk starting where the last one ended.
    auto next = [&](int k, walk::Lane& lane) {
      const int64_t row = first + k;
      if (row >= rows || (lane.query >= 0 && ++x[k] == res[0])) {
        lane.query = -1;
        return;
      }
      int32_t from = lane.cell;
      if (lane.query < 0) {  // the row's first walk
        y[k] = row % res[1], z[k] = row / res[1], x[k] = 1;
        from = seeds_[grid_.index(0, y[k], z[k])];
      }
      walk::start(lane, x[k], grid_.center(x[k], y[k], z[k]), from, mesh);
    };
    auto done = [&](int k, const walk::Lane& lane, int32_t) {
      seeds_[grid_.index(x[k], y[k], z[k])] = lane.cell;  // inside, or the hull cell nearest
    };
    walk::interleave(positions, mesh, next, done, c);
  }
}

int32_t WalkLocator::start_cell(Vec3 q, int32_t near_vertex) const {
  const bool lagrangian = start_ == Start::kLagrangian && near_vertex >= 0;
  return lagrangian ? vertex_cell_[near_vertex] : seeds_[grid_.index(q)];
}

int32_t WalkLocator::locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const {
  if (seeds_.empty() || !is_finite(q)) return -1;
  return visibility_walk(*positions_, *mesh_, q, start_cell(q, near_vertex), counters).cell;
}

std::vector<int32_t> WalkLocator::locate_all(const std::vector<Vec3>& queries,
                                             const std::vector<int32_t>& near, int threads,
                                             LocateCounters& counters) const {
  if (seeds_.empty()) return std::vector<int32_t>(queries.size(), -1);
  return walk::locate_by_walks(
      *positions_, *mesh_, queries, threads, counters,
      [&](Vec3 q, int64_t i) { return start_cell(q, near.empty() ? -1 : near[i]); });
}

size_t WalkLocator::memory_bytes() const {
  return vertex_cell_.capacity() * sizeof(int32_t) + seeds_.capacity() * sizeof(int32_t);
}

}  // namespace ddmesh
