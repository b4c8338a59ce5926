#include "ddmesh/locate/compact_grid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/geometry.hpp"

namespace ddmesh {

CompactGrid::CompactGrid(double density) : density_(density) {
  if (!(density > 0) || !std::isfinite(density))
    throw InputError("grid density rho must be a positive number");
}

void CompactGrid::check_memory(double bytes, double grid_cells, uint64_t entries) const {
  std::ostringstream what;
  what << "compact grid: " << mesh_->size() << " tetrahedra, " << grid_cells << " grid cells";
  if (entries) what << " and " << entries << " list entries (rho = " << density_ << ")";
  check_locator_memory(bytes, what.str());
}

void CompactGrid::build(const std::vector<Vec3>& positions, const TetMesh& mesh, int) {
  positions_ = &positions;
  mesh_ = &mesh;
  const size_t N = mesh.size();
  grid_ = UniformGrid::around(positions, density_ * double(N));  // M = rho N
  const uint64_t M = grid_.cell_count();
  check_memory(double(M + 1) * sizeof(uint64_t), double(M), 0);
  C_.assign(M + 1, 0);

  auto for_each_overlapped = [&](size_t t, auto&& visit) {
    const auto& v = mesh.cells[t];
    Vec3 pmin = positions[v[0]], pmax = pmin;
    for (int i = 1; i < 4; ++i) {
      pmin = min(pmin, positions[v[i]]);
      pmax = max(pmax, positions[v[i]]);
    }
    const int64_t x0 = grid_.coordinate(pmin.x, 0), x1 = grid_.coordinate(pmax.x, 0);
    const int64_t y0 = grid_.coordinate(pmin.y, 1), y1 = grid_.coordinate(pmax.y, 1);
    const int64_t z0 = grid_.coordinate(pmin.z, 2), z1 = grid_.coordinate(pmax.z, 2);
    for (int64_t z = z0; z <= z1; ++z)
      for (int64_t y = y0; y <= y1; ++y)
        for (int64_t x = x0; x <= x1; ++x) visit(grid_.index(x, y, z));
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
  if (!grid_.contains(q)) return -1;  // outside the bounding box, or NaN
  const uint64_t i = grid_.index(q);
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
