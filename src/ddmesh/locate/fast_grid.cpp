#include "ddmesh/locate/fast_grid.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/locate/query_chunks.hpp"
#include "ddmesh/locate/walk.hpp"

namespace ddmesh {

FastGrid::FastGrid(double density) : density_(density) {
  if (!(density > 0) || !std::isfinite(density))
    throw InputError("grid density rho must be a positive number");
}

template <typename Visit>
void FastGrid::for_each_overlapped(size_t t, Visit&& visit) const {
  const auto& p = corners_[t];
  Vec3 pmin = p[0], pmax = p[0];
  for (int i = 1; i < 4; ++i) {
    pmin = min(pmin, p[i]);
    pmax = max(pmax, p[i]);
  }
  const int64_t x0 = grid_.coordinate(pmin.x, 0), x1 = grid_.coordinate(pmax.x, 0);
  const int64_t y0 = grid_.coordinate(pmin.y, 1), y1 = grid_.coordinate(pmax.y, 1);
  const int64_t z0 = grid_.coordinate(pmin.z, 2), z1 = grid_.coordinate(pmax.z, 2);
  const bool single = x0 == x1 && y0 == y1 && z0 == z1;
  if ((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) > kMaxBoxCells) {
    // A large tetrahedron: only the grid cells of its corners and its centroid, the walk
    // reaches it from there.
    std::array<uint64_t, 5> at;
    const Vec3 centroid = 0.25 * (p[0] + p[1] + p[2] + p[3]);
    for (int i = 0; i < 5; ++i) {
      at[i] = grid_.index(i < 4 ? p[i] : centroid);
    }
    std::sort(at.begin(), at.end());
    for (int i = 0; i < 5; ++i)
      if ((i == 0 || at[i] != at[i - 1]) && listed(at[i])) visit(at[i]);
    return;
  }
  // Outward face normals n and offsets n . a, for the plane test.
  std::array<Vec3, 4> n;
  std::array<double, 4> d, tol;
  if (!single)
    for (int i = 0; i < 4; ++i) {
      const auto& f = kOutwardFace[i];
      n[i] = cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]]);
      d[i] = dot(n[i], p[f[0]]);
      // Rounding of n, d and the box: a relative 1e-10 is far above it.
      const double scale = std::fabs(p[f[0]].x) + std::fabs(p[f[0]].y) + std::fabs(p[f[0]].z) +
                           norm(grid_.cell_size) + norm(pmax - pmin);
      tol[i] = 1e-10 * (std::fabs(n[i].x) + std::fabs(n[i].y) + std::fabs(n[i].z)) * scale;
    }
  const Vec3 half = 0.5 * grid_.cell_size;
  for (int64_t z = z0; z <= z1; ++z)
    for (int64_t y = y0; y <= y1; ++y)
      for (int64_t x = x0; x <= x1; ++x) {
        if (!listed(grid_.index(x, y, z))) continue;
        if (!single) {
          // The grid cell's box is wholly outside face i when its corner nearest the plane
          // is outside: n . center - sum |n_j| half_j > d.
          const Vec3 c = grid_.center(x, y, z);
          bool outside = false;
          for (int i = 0; i < 4 && !outside; ++i) {
            const double reach = std::fabs(n[i].x) * half.x + std::fabs(n[i].y) * half.y +
                                 std::fabs(n[i].z) * half.z;
            outside = dot(n[i], c) - reach - d[i] > tol[i];
          }
          if (outside) continue;
        }
        visit(grid_.index(x, y, z));
      }
}

void FastGrid::build(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads) {
  positions_ = &positions;
  mesh_ = &mesh;
  const int64_t N = int64_t(mesh.size());
  check_locator_memory(double(N) * (sizeof(corners_[0]) + 16.0 * density_ + 12.0),
                       "grid+ over " + std::to_string(N) + " tetrahedra");
  grid_ = UniformGrid::around(positions, density_ * double(N));  // M = rho N
  const uint64_t M = grid_.cell_count();

  // The material regions first: a grid cell that lies in one region needs no list, and only
  // the tetrahedra that reach a mixed grid cell go into lists (for a large one: by a corner
  // or its centroid, as for_each_overlapped).
  regions_.build(positions, mesh, grid_, threads);
  std::vector<uint8_t> listed_tet(static_cast<size_t>(N));
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t t = 0; t < N; ++t) {
    const auto& v = mesh.cells[t];
    const std::array<Vec3, 4> p = {positions[v[0]], positions[v[1]], positions[v[2]],
                                   positions[v[3]]};
    const Vec3 lo = min(min(p[0], p[1]), min(p[2], p[3]));
    const Vec3 hi = max(max(p[0], p[1]), max(p[2], p[3]));
    const int64_t x0 = grid_.coordinate(lo.x, 0), x1 = grid_.coordinate(hi.x, 0);
    const int64_t y0 = grid_.coordinate(lo.y, 1), y1 = grid_.coordinate(hi.y, 1);
    const int64_t z0 = grid_.coordinate(lo.z, 2), z1 = grid_.coordinate(hi.z, 2);
    bool any = false;
    if ((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) > kMaxBoxCells) {  // as for_each_overlapped
      const Vec3 centroid = 0.25 * (p[0] + p[1] + p[2] + p[3]);
      for (const Vec3& c : {p[0], p[1], p[2], p[3], centroid}) any |= listed(grid_.index(c));
    } else {
      for (int64_t z = z0; z <= z1; ++z)
        for (int64_t y = y0; y <= y1; ++y)
          for (int64_t x = x0; x <= x1; ++x) any |= listed(grid_.index(x, y, z));
    }
    listed_tet[t] = any;
  }
  tets_.clear();
  for (int64_t t = 0; t < N; ++t)
    if (listed_tet[t]) tets_.push_back(uint32_t(t));
  const int64_t T = int64_t(tets_.size());
  corners_.resize(size_t(T));
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t j = 0; j < T; ++j) {
    const auto& v = mesh.cells[tets_[j]];
    corners_[j] = {positions[v[0]], positions[v[1]], positions[v[2]], positions[v[3]]};
  }

  C_.assign(M + 1, 0);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 8192)
  for (int64_t t = 0; t < T; ++t)
    for_each_overlapped(size_t(t), [&](uint64_t j) {
      std::atomic_ref<uint64_t>(C_[j]).fetch_add(1, std::memory_order_relaxed);
    });
  for (uint64_t i = 1; i <= M; ++i) C_[i] += C_[i - 1];
  check_locator_memory(double(C_[M]) * 4 + double(M) * 16 + double(T) * sizeof(corners_[0]),
                       "grid+ lists over " + std::to_string(N) + " tetrahedra");
  L_.resize(C_[M]);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 8192)
  for (int64_t t = 0; t < T; ++t)
    for_each_overlapped(size_t(t), [&](uint64_t j) {
      const uint64_t at = std::atomic_ref<uint64_t>(C_[j]).fetch_sub(1, std::memory_order_relaxed);
      L_[at - 1] = uint32_t(t);
    });
    // C[i] is now the start of list i; sort each list so the grid does not depend on threads.
#pragma omp parallel for num_threads(threads) schedule(dynamic, 4096)
  for (int64_t i = 0; i < int64_t(M); ++i)
    if (C_[i + 1] - C_[i] > 1)
      std::sort(L_.begin() + int64_t(C_[i]), L_.begin() + int64_t(C_[i + 1]));
}

int32_t FastGrid::locate(Vec3 q, int32_t, LocateCounters& counters) const {
  if (!grid_.contains(q)) return -1;  // outside the bounding box, or NaN
  const uint64_t i = grid_.index(q);
  for (uint64_t k = C_[i]; k < C_[i + 1]; ++k) {
    ++counters.inside_tests;
    if (tetrahedron_contains(corners_[L_[k]], q)) return int32_t(tets_[L_[k]]);
  }
  if (regions_.empty()) return -1;
  // Not in a listed tetrahedron: a large one holds it, or none does, or the grid cell lies in
  // one region and has no list. Walk from nearby.
  return visibility_walk(*positions_, *mesh_, q, regions_.seed(i), counters).cell;
}

std::vector<Label> FastGrid::label_all(const std::vector<Vec3>& queries,
                                       const std::vector<int32_t>& near,
                                       const std::vector<Label>& old_labels, int threads,
                                       LocateCounters& counters) const {
  const int64_t n = int64_t(queries.size());
  std::vector<Label> labels(n, kAir);
  auto label_chunk = [&](int64_t begin, int64_t end, LocateCounters& local) {
    for (int64_t i = begin; i < end; ++i) {
      const Vec3 q = queries[i];
      const int32_t r = is_finite(q) && !regions_.empty() ? regions_.region(grid_.index(q))
                                                          : MaterialRegions::kOutside;
      if (r != MaterialRegions::kMixed) {
        // A region's label, no inside test (also outside the bounding box: the grid's cells
        // at its border reach beyond it).
        ++local.by_region;
        if (r >= 0) labels[i] = r;
        local.outside += r < 0;
        continue;
      }
      const int32_t cell = locate(q, near.empty() ? -1 : near[i], local);
      if (cell >= 0)
        labels[i] = old_labels[cell];
      else
        ++local.outside;
    }
  };
  for_each_query_chunk(n, threads, counters, label_chunk);
  return labels;
}

size_t FastGrid::memory_bytes() const {
  return corners_.capacity() * sizeof(corners_[0]) + tets_.capacity() * sizeof(uint32_t) +
         C_.capacity() * sizeof(uint64_t) + L_.capacity() * sizeof(uint32_t) +
         regions_.memory_bytes();
}

}  // namespace ddmesh
