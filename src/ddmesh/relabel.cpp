#include "ddmesh/relabel.hpp"

#include "ddmesh/geometry.hpp"

namespace ddmesh {

std::vector<Vec3> reverse_advected_circumcenters(const std::vector<Vec3>& positions,
                                                 const std::vector<Vec3>& previous,
                                                 const TetMesh& mesh, int threads) {
  const int64_t n = int64_t(mesh.size());
  std::vector<Vec3> queries(n);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t c = 0; c < n; ++c) {
    const auto& v = mesh.cells[c];
    const std::array<Vec3, 4> t = {positions[v[0]], positions[v[1]], positions[v[2]],
                                   positions[v[3]]};
    Vec3 displacement;
    for (int i = 0; i < 4; ++i) displacement += t[i] - previous[v[i]];
    queries[c] = circumcenter(t) - 0.25 * displacement;
  }
  return queries;
}

std::vector<Label> relabel(const PointLocator& locator, const std::vector<Label>& old_labels,
                           const std::vector<Vec3>& queries, int threads, RelabelStats* stats) {
  const int64_t n = int64_t(queries.size());
  std::vector<Label> labels(n);
  uint64_t tests = 0, outside = 0;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 4096) reduction(+ : tests, outside)
  for (int64_t q = 0; q < n; ++q) {
    uint64_t t = 0;
    const int32_t cell = locator.locate(queries[q], t);
    tests += t;
    if (cell < 0) ++outside;
    labels[q] = cell < 0 ? kAir : old_labels[cell];
  }
  if (stats) {
    stats->queries += uint64_t(n);
    stats->inside_tests += tests;
    stats->outside += outside;
  }
  return labels;
}

}  // namespace ddmesh
