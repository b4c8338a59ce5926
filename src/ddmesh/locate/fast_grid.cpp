#include "ddmesh/locate/fast_grid.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>

#include "ddmesh/error.hpp"
#include "ddmesh/geometry.hpp"
#include "ddmesh/locate/grid_coordinate.hpp"
#include "ddmesh/locate/walk.hpp"

namespace ddmesh {

namespace {

void check_memory(double bytes, size_t cells) {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  const double budget = pages > 0 && page > 0 ? double(pages) * double(page) / 2 : 1e10;
  if (bytes <= budget) return;
  std::ostringstream msg;
  msg << "grid+: " << cells << " tetrahedra would need " << std::llround(bytes / (1 << 20))
      << " MiB, more than half of this machine's memory";
  throw InputError(msg.str());
}

}  // namespace

FastGrid::FastGrid(double density) : density_(density) {
  if (!(density > 0) || !std::isfinite(density))
    throw InputError("grid density rho must be a positive number");
}

int64_t FastGrid::grid_coordinate(double p, int axis) const {
  return ddmesh::grid_coordinate(p, lo_[axis], scale_[axis], res_[axis]);
}

template <typename Visit>
void FastGrid::for_each_overlapped(size_t t, Visit&& visit) const {
  const auto& p = corners_[t];
  Vec3 pmin = p[0], pmax = p[0];
  for (int i = 1; i < 4; ++i) {
    pmin = min(pmin, p[i]);
    pmax = max(pmax, p[i]);
  }
  const int64_t x0 = grid_coordinate(pmin.x, 0), x1 = grid_coordinate(pmax.x, 0);
  const int64_t y0 = grid_coordinate(pmin.y, 1), y1 = grid_coordinate(pmax.y, 1);
  const int64_t z0 = grid_coordinate(pmin.z, 2), z1 = grid_coordinate(pmax.z, 2);
  const bool single = x0 == x1 && y0 == y1 && z0 == z1;
  if ((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) > kMaxBoxCells) {
    // A large tetrahedron: only the grid cells of its corners and its centroid, the walk
    // reaches it from there.
    std::array<uint64_t, 5> at;
    const Vec3 centroid = 0.25 * (p[0] + p[1] + p[2] + p[3]);
    for (int i = 0; i < 5; ++i) {
      const Vec3 c = i < 4 ? p[i] : centroid;
      at[i] = uint64_t((grid_coordinate(c.z, 2) * res_[1] + grid_coordinate(c.y, 1)) * res_[0] +
                       grid_coordinate(c.x, 0));
    }
    std::sort(at.begin(), at.end());
    for (int i = 0; i < 5; ++i)
      if (i == 0 || at[i] != at[i - 1]) visit(at[i]);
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
                           norm(cell_size_) + norm(pmax - pmin);
      tol[i] = 1e-10 * (std::fabs(n[i].x) + std::fabs(n[i].y) + std::fabs(n[i].z)) * scale;
    }
  const Vec3 half = 0.5 * cell_size_;
  for (int64_t z = z0; z <= z1; ++z)
    for (int64_t y = y0; y <= y1; ++y)
      for (int64_t x = x0; x <= x1; ++x) {
        if (!single) {
          // The grid cell's box is wholly outside face i when its corner nearest the plane
          // is outside: n . center - sum |n_j| half_j > d.
          const Vec3 c =
              lo_ + Vec3{(double(x) + 0.5) * cell_size_.x, (double(y) + 0.5) * cell_size_.y,
                         (double(z) + 0.5) * cell_size_.z};
          bool outside = false;
          for (int i = 0; i < 4 && !outside; ++i) {
            const double reach = std::fabs(n[i].x) * half.x + std::fabs(n[i].y) * half.y +
                                 std::fabs(n[i].z) * half.z;
            outside = dot(n[i], c) - reach - d[i] > tol[i];
          }
          if (outside) continue;
        }
        visit(uint64_t((z * res_[1] + y) * res_[0] + x));
      }
}

void FastGrid::build(const std::vector<Vec3>& positions, const TetMesh& mesh) {
  positions_ = &positions;
  mesh_ = &mesh;
  const int64_t N = int64_t(mesh.size());
  check_memory(double(N) * (sizeof(corners_[0]) + 16.0 * density_ + 12.0), size_t(N));
  lo_ = hi_ = positions.empty() ? Vec3{} : positions[0];
  for (const Vec3& p : positions) {
    lo_ = min(lo_, p);
    hi_ = max(hi_, p);
  }
  const Vec3 S = hi_ - lo_;
  const double V = S.x * S.y * S.z;
  const double k = V > 0 ? std::cbrt(density_ * double(std::max<int64_t>(N, 1)) / V) : 0.0;
  for (int i = 0; i < 3; ++i) {
    res_[i] = std::max<int64_t>(1, std::llround(S[i] * k));
    scale_[i] = S[i] > 0 ? double(res_[i]) / S[i] : 0.0;
    cell_size_[i] = S[i] / double(res_[i]);
  }
  const uint64_t M = uint64_t(res_[0]) * uint64_t(res_[1]) * uint64_t(res_[2]);

  corners_.resize(size_t(N));
#pragma omp parallel for schedule(static)
  for (int64_t t = 0; t < N; ++t) {
    const auto& v = mesh.cells[t];
    corners_[t] = {positions[v[0]], positions[v[1]], positions[v[2]], positions[v[3]]};
  }

  C_.assign(M + 1, 0);
#pragma omp parallel for schedule(dynamic, 8192)
  for (int64_t t = 0; t < N; ++t)
    for_each_overlapped(size_t(t), [&](uint64_t j) {
      std::atomic_ref<uint64_t>(C_[j]).fetch_add(1, std::memory_order_relaxed);
    });
  for (uint64_t i = 1; i <= M; ++i) C_[i] += C_[i - 1];
  check_memory(double(C_[M]) * 4 + double(M) * 8 + double(N) * sizeof(corners_[0]), size_t(N));
  L_.resize(C_[M]);
#pragma omp parallel for schedule(dynamic, 8192)
  for (int64_t t = 0; t < N; ++t)
    for_each_overlapped(size_t(t), [&](uint64_t j) {
      const uint64_t at = std::atomic_ref<uint64_t>(C_[j]).fetch_sub(1, std::memory_order_relaxed);
      L_[at - 1] = uint32_t(t);
    });
    // C[i] is now the start of list i; sort each list so the grid does not depend on threads.
#pragma omp parallel for schedule(dynamic, 4096)
  for (int64_t i = 0; i < int64_t(M); ++i)
    if (C_[i + 1] - C_[i] > 1)
      std::sort(L_.begin() + int64_t(C_[i]), L_.begin() + int64_t(C_[i + 1]));
  // Where a list is empty, a walk starts from the head of the last non-empty list before it.
  start_.assign(M, N > 0 ? 0 : -1);
  int32_t last = N > 0 ? 0 : -1;
  for (uint64_t i = 0; i < M; ++i)
    start_[i] = C_[i + 1] > C_[i] ? (last = int32_t(L_[C_[i]])) : last;
}

int32_t FastGrid::locate(Vec3 q, int32_t, LocateCounters& counters) const {
  if (!(q.x >= lo_.x && q.y >= lo_.y && q.z >= lo_.z && q.x <= hi_.x && q.y <= hi_.y &&
        q.z <= hi_.z))
    return -1;  // outside the bounding box, or NaN
  const uint64_t i =
      uint64_t((grid_coordinate(q.z, 2) * res_[1] + grid_coordinate(q.y, 1)) * res_[0] +
               grid_coordinate(q.x, 0));
  for (uint64_t k = C_[i]; k < C_[i + 1]; ++k) {
    ++counters.inside_tests;
    if (tetrahedron_contains(corners_[L_[k]], q)) return int32_t(L_[k]);
  }
  if (start_.empty() || start_[i] < 0) return -1;
  // Not in a listed tetrahedron: a large one holds it, or none does. Walk from nearby.
  return visibility_walk(*positions_, *mesh_, q, start_[i], counters).cell;
}

size_t FastGrid::memory_bytes() const {
  return corners_.capacity() * sizeof(corners_[0]) + C_.capacity() * sizeof(uint64_t) +
         L_.capacity() * sizeof(uint32_t) + start_.capacity() * sizeof(int32_t);
}

}  // namespace ddmesh
