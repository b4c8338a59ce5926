#include "ddmesh/locate/compact_grid.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ddmesh/error.hpp"
#include "ddmesh/geometry.hpp"
#include "ddmesh/locate/grid_coordinate.hpp"

namespace ddmesh {

namespace {

uint64_t memory_budget_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? uint64_t(pages) * uint64_t(page) / 2 : (uint64_t(1) << 34);
}

}  // namespace

CompactGrid::CompactGrid(double density) : density_(density) {
  if (!(density > 0) || !std::isfinite(density))
    throw InputError("grid density rho must be a positive number");
}

void CompactGrid::check_memory(double bytes, double grid_cells, uint64_t entries) {
  if (bytes <= double(memory_budget_bytes())) return;
  C_.clear();
  C_.shrink_to_fit();
  std::ostringstream msg;
  msg << "compact grid: " << mesh_->size() << " tetrahedra, " << grid_cells << " grid cells";
  if (entries) msg << " and " << entries << " list entries";
  msg << " would take " << bytes / double(1 << 20)
      << " MiB, more than half of this machine's memory (rho = " << density_ << ")";
  throw InputError(msg.str());
}

int64_t CompactGrid::grid_coordinate(double p, int axis) const {
  return ddmesh::grid_coordinate(p, lo_[axis], scale_[axis], res_[axis]);
}

void CompactGrid::build(const std::vector<Vec3>& positions, const TetMesh& mesh) {
  positions_ = &positions;
  mesh_ = &mesh;
  const size_t N = mesh.size();
  lo_ = hi_ = positions.empty() ? Vec3{} : positions[0];
  for (const Vec3& p : positions) {
    lo_ = min(lo_, p);
    hi_ = max(hi_, p);
  }
  // Equation (2): M_i = S_i * cbrt(rho N / V), so that M = rho N grid cells are near cubes.
  // (The thesis prints a square root; in 3D the cube root gives M = rho N.)
  const Vec3 S = hi_ - lo_;
  const double V = S.x * S.y * S.z;
  const double k = V > 0 ? std::cbrt(density_ * double(std::max<size_t>(N, 1)) / V) : 0.0;
  double cells = 1;
  for (int i = 0; i < 3; ++i) cells *= std::fmax(1.0, std::round(S[i] * k));
  check_memory(cells * sizeof(uint64_t), cells, 0);  // before any integer can overflow
  for (int i = 0; i < 3; ++i) {
    res_[i] = std::max<int64_t>(1, std::llround(S[i] * k));
    scale_[i] = S[i] > 0 ? double(res_[i]) / S[i] : 0.0;
  }
  const uint64_t M = uint64_t(res_[0]) * uint64_t(res_[1]) * uint64_t(res_[2]);
  C_.assign(M + 1, 0);

  auto for_each_overlapped = [&](size_t t, auto&& visit) {
    const auto& v = mesh.cells[t];
    Vec3 pmin = positions[v[0]], pmax = pmin;
    for (int i = 1; i < 4; ++i) {
      pmin = min(pmin, positions[v[i]]);
      pmax = max(pmax, positions[v[i]]);
    }
    const int64_t x0 = grid_coordinate(pmin.x, 0), x1 = grid_coordinate(pmax.x, 0);
    const int64_t y0 = grid_coordinate(pmin.y, 1), y1 = grid_coordinate(pmax.y, 1);
    const int64_t z0 = grid_coordinate(pmin.z, 2), z1 = grid_coordinate(pmax.z, 2);
    for (int64_t z = z0; z <= z1; ++z)
      for (int64_t y = y0; y <= y1; ++y)
        for (int64_t x = x0; x <= x1; ++x) visit(uint64_t((z * res_[1] + y) * res_[0] + x));
  };

  // Figure 11, lines 1-5: count the tetrahedra overlapping each grid cell.
  for (size_t t = 0; t < N; ++t) for_each_overlapped(t, [&](uint64_t j) { ++C_[j]; });
  // Lines 7-9: prefix sums; C[i] is now one past the end of grid cell i's list.
  for (uint64_t i = 1; i <= M; ++i) C_[i] += C_[i - 1];

  const uint64_t entries = C_[M];
  check_memory(double(entries) * sizeof(uint32_t) + double(C_.size()) * sizeof(uint64_t), double(M),
               entries);
  L_.assign(entries, 0);
  // Lines 11-15: fill the lists backwards; C[i] ends as the start of grid cell i's list.
  for (size_t t = N; t-- > 0;)
    for_each_overlapped(t, [&](uint64_t j) { L_[--C_[j]] = uint32_t(t); });
}

int32_t CompactGrid::locate(Vec3 q, int32_t /*near_vertex*/, LocateCounters& counters) const {
  if (!(q.x >= lo_.x && q.y >= lo_.y && q.z >= lo_.z && q.x <= hi_.x && q.y <= hi_.y &&
        q.z <= hi_.z))
    return -1;  // outside the bounding box, or NaN
  const uint64_t i =
      uint64_t((grid_coordinate(q.z, 2) * res_[1] + grid_coordinate(q.y, 1)) * res_[0] +
               grid_coordinate(q.x, 0));
  const auto& P = *positions_;
  for (uint64_t k = C_[i]; k < C_[i + 1]; ++k) {
    const auto& v = mesh_->cells[L_[k]];
    ++counters.inside_tests;
    if (tetrahedron_contains({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, q)) return int32_t(L_[k]);
  }
  return -1;
}

size_t CompactGrid::memory_bytes() const {
  return C_.capacity() * sizeof(uint64_t) + L_.capacity() * sizeof(uint32_t);
}

}  // namespace ddmesh
