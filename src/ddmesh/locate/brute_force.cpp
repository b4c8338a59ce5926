#include "ddmesh/locate/brute_force.hpp"

#include "ddmesh/core/geometry.hpp"

namespace ddmesh {

void BruteForceLocator::build(const std::vector<Vec3>& positions, const TetMesh& mesh, int) {
  positions_ = &positions;
  mesh_ = &mesh;
  boxes_.resize(mesh.size());
  for (size_t c = 0; c < mesh.size(); ++c) {
    const auto& v = mesh.cells[c];
    Vec3 lo = positions[v[0]], hi = lo;
    for (int i = 1; i < 4; ++i) {
      lo = min(lo, positions[v[i]]);
      hi = max(hi, positions[v[i]]);
    }
    boxes_[c] = {lo, hi};
  }
}

int32_t BruteForceLocator::locate(Vec3 q, int32_t /*near_vertex*/, LocateCounters& counters) const {
  const auto& P = *positions_;
  for (size_t c = 0; c < boxes_.size(); ++c) {
    const auto& [lo, hi] = boxes_[c];
    if (q.x < lo.x || q.y < lo.y || q.z < lo.z || q.x > hi.x || q.y > hi.y || q.z > hi.z) continue;
    const auto& v = mesh_->cells[c];
    ++counters.inside_tests;
    if (tetrahedron_contains({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, q)) return int32_t(c);
  }
  return -1;
}

}  // namespace ddmesh
