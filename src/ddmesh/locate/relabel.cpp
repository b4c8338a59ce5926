#include "ddmesh/locate/relabel.hpp"

#include <algorithm>
#include <unordered_map>

#include "ddmesh/core/geometry.hpp"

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

std::vector<int32_t> old_indices(const PointSet& before, const PointSet& now) {
  // Ids are allocated densely from 0, so a table indexed by id is the fast map; fall back to
  // a hash map should they be sparse.
  uint64_t max_id = 0;
  for (uint64_t id : before.ids) max_id = std::max(max_id, id);
  std::vector<int32_t> out(now.size(), -1);
  if (max_id < 8 * (before.size() + now.size()) + 1024) {
    std::vector<int32_t> index_of(max_id + 1, -1);
    for (size_t i = 0; i < before.size(); ++i) index_of[before.ids[i]] = int32_t(i);
    for (size_t i = 0; i < now.size(); ++i)
      if (now.ids[i] <= max_id) out[i] = index_of[now.ids[i]];
  } else {
    std::unordered_map<uint64_t, int32_t> index_of;
    for (size_t i = 0; i < before.size(); ++i) index_of[before.ids[i]] = int32_t(i);
    for (size_t i = 0; i < now.size(); ++i)
      if (const auto it = index_of.find(now.ids[i]); it != index_of.end()) out[i] = it->second;
  }
  return out;
}

std::vector<int32_t> near_old_vertices(const TetMesh& mesh, const std::vector<int32_t>& old_index,
                                       int threads) {
  const int64_t n = int64_t(mesh.size());
  std::vector<int32_t> near(n, -1);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t c = 0; c < n; ++c)
    for (uint32_t v : mesh.cells[c])
      if (old_index[v] >= 0) {
        near[c] = old_index[v];
        break;
      }
  return near;
}

std::vector<Label> relabel(const PointLocator& locator, const std::vector<Label>& old_labels,
                           const std::vector<Vec3>& queries, const std::vector<int32_t>& near,
                           int threads, LocateCounters* counters) {
  LocateCounters work;
  std::vector<Label> labels = locator.label_all(queries, near, old_labels, threads, work);
  if (counters) *counters += work;
  return labels;
}

std::vector<Label> relabel_cells(const PointLocator& locator, const Frame& old,
                                 const PointSet& points, const std::vector<Vec3>& previous,
                                 const TetMesh& mesh, int threads, LocateCounters& counters) {
  const auto queries = reverse_advected_circumcenters(points.positions, previous, mesh, threads);
  const auto near = locator.uses_near_vertex()
                        ? near_old_vertices(mesh, old_indices(old.points, points), threads)
                        : std::vector<int32_t>{};
  return relabel(locator, old.mesh.labels, queries, near, threads, &counters);
}

}  // namespace ddmesh
