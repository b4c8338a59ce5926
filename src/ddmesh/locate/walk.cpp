#include "ddmesh/locate/walk.hpp"

#include <algorithm>
#include <cmath>

#include "ddmesh/geometry.hpp"

namespace ddmesh {

void WalkLocator::build(const std::vector<Vec3>& positions, const TetMesh& mesh) {
  positions_ = &positions;
  mesh_ = &mesh;
  vertex_cell_.assign(positions.size(), -1);
  const int64_t n = int64_t(mesh.size());
  for (int64_t c = 0; c < n; ++c)
    for (uint32_t v : mesh.cells[c]) vertex_cell_[v] = int32_t(c);

  Vec3 hi = lo_ = positions.empty() ? Vec3{} : positions[0];
  for (const Vec3& p : positions) {
    lo_ = min(lo_, p);
    hi = max(hi, p);
  }
  const Vec3 S = hi - lo_;
  const double volume = std::max(S.x * S.y * S.z, 1e-300);
  const double k = std::cbrt(std::max(1.0, double(n) / 16.0) / volume);
  for (int i = 0; i < 3; ++i) {
    res_[i] = std::clamp<int64_t>(std::llround(S[i] * k), 1, 1 << 20);
    scale_[i] = S[i] > 0 ? double(res_[i]) / S[i] : 0.0;
  }
  // Each grid cell's seed: a mesh cell incident to a vertex lying in it. Empty grid cells
  // take the seed of the last non-empty one before them.
  seeds_.assign(size_t(res_[0] * res_[1] * res_[2]), -1);
  for (size_t v = 0; v < positions.size(); ++v) {
    if (vertex_cell_[v] < 0) continue;
    const Vec3 p = positions[v];
    int64_t g[3];
    for (int i = 0; i < 3; ++i)
      g[i] = std::clamp<int64_t>(int64_t((p[i] - lo_[i]) * scale_[i]), 0, res_[i] - 1);
    seeds_[size_t((g[2] * res_[1] + g[1]) * res_[0] + g[0])] = vertex_cell_[v];
  }
  int32_t last = n > 0 ? 0 : -1;
  for (int32_t& s : seeds_) s = s < 0 ? last : (last = s);
}

int32_t WalkLocator::seed_cell(Vec3 q) const {
  int64_t g[3];
  for (int i = 0; i < 3; ++i) {
    const double t = std::floor((q[i] - lo_[i]) * scale_[i]);
    g[i] = int64_t(std::fmin(std::fmax(t, 0.0), double(res_[i] - 1)));  // NaN goes to 0
  }
  return seeds_[size_t((g[2] * res_[1] + g[1]) * res_[0] + g[0])];
}

int32_t WalkLocator::locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const {
  if (mesh_->size() == 0 || !is_finite(q)) return -1;
  const auto& P = *positions_;
  int32_t cell =
      near_vertex >= 0 && vertex_cell_[near_vertex] >= 0 ? vertex_cell_[near_vertex] : seed_cell(q);
  int32_t from = -1;
  // Every step crosses a face toward the query, so a walk in a Delaunay mesh never revisits
  // a cell; the bound only guards against a mesh that is not Delaunay.
  for (size_t visited = 0; visited <= mesh_->size(); ++visited) {
    ++counters.inside_tests;
    const auto& v = mesh_->cells[cell];
    const auto& nb = mesh_->neighbors[cell];
    const std::array<Vec3, 4> t = {P[v[0]], P[v[1]], P[v[2]], P[v[3]]};
    int exit = -1;
    for (int i = 0; i < 4 && exit < 0; ++i) {
      if (nb[i] == from && from >= 0) continue;  // the face just crossed: q is on this side
      const auto& f = kOutwardFace[i];
      if (perturbed_side(t[f[0]], t[f[2]], t[f[1]], q) < 0) exit = i;
    }
    if (exit < 0) return cell;
    if (nb[exit] < 0) return -1;  // beyond a hull face: outside the convex hull
    from = cell;
    cell = nb[exit];
    ++counters.walk_steps;
  }
  // Not reached on a Delaunay mesh; answer by testing every cell.
  for (size_t c = 0; c < mesh_->size(); ++c) {
    const auto& v = mesh_->cells[c];
    ++counters.inside_tests;
    if (tetrahedron_contains({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, q)) return int32_t(c);
  }
  return -1;
}

size_t WalkLocator::memory_bytes() const {
  return vertex_cell_.capacity() * sizeof(int32_t) + seeds_.capacity() * sizeof(int32_t);
}

}  // namespace ddmesh
