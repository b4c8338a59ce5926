#include "ddmesh/locate/region_grid.hpp"

#include <cmath>

#include "ddmesh/core/error.hpp"
#include "ddmesh/locate/interleaved_walk.hpp"
#include "ddmesh/locate/query_chunks.hpp"

namespace ddmesh {

RegionGrid::RegionGrid(double density) : density_(density) {
  if (!(density > 0) || !std::isfinite(density))
    throw InputError("the region grid's density must be a positive number");
}

void RegionGrid::build(const std::vector<Vec3>& P, const TetMesh& mesh, int threads) {
  positions_ = &P;
  mesh_ = &mesh;
  grid_ = UniformGrid::around(P, density_ * double(mesh.size()));
  const uint64_t m = mesh.size() ? grid_.cell_count() : 0;
  check_locator_memory(double(m) * 2 * sizeof(int32_t),
                       "the region grid of " + std::to_string(m) + " cells");
  regions_.build(P, mesh, grid_, threads);
}

int32_t RegionGrid::locate(Vec3 q, int32_t, LocateCounters& counters) const {
  if (regions_.empty() || !is_finite(q)) return -1;
  return visibility_walk(*positions_, *mesh_, q, regions_.seed(grid_.index(q)), counters).cell;
}

std::vector<int32_t> RegionGrid::locate_all(const std::vector<Vec3>& queries,
                                            const std::vector<int32_t>&, int threads,
                                            LocateCounters& counters) const {
  if (regions_.empty()) return std::vector<int32_t>(queries.size(), -1);
  return walk::locate_by_walks(*positions_, *mesh_, queries, threads, counters,
                               [&](Vec3 q, int64_t) { return regions_.seed(grid_.index(q)); });
}

std::vector<Label> RegionGrid::label_all(const std::vector<Vec3>& queries,
                                         const std::vector<int32_t>& near,
                                         const std::vector<Label>& old_labels, int threads,
                                         LocateCounters& counters) const {
  if (regions_.empty())
    return PointLocator::label_all(queries, near, old_labels, threads, counters);
  const int64_t n = int64_t(queries.size());
  std::vector<Label> labels(n, kAir);
  const auto& P = *positions_;
  const auto& mesh = *mesh_;
  auto label_chunk = [&](int64_t begin, int64_t end, LocateCounters& local) {
    int64_t i = begin;
    // Labels the queries whose grid cell knows its region, up to one that must walk, which
    // the lane takes.
    auto next = [&](int, walk::Lane& lane) {
      lane.query = -1;
      for (; i < end; ++i) {
        const Vec3 q = queries[i];
        if (!is_finite(q)) {
          ++local.outside;
          continue;
        }
        const uint64_t k = grid_.index(q);
        const int32_t r = regions_.region(k);
        if (r == MaterialRegions::kMixed) {
          walk::start(lane, i++, q, regions_.seed(k), mesh);
          return;
        }
        ++local.by_region;
        if (r == MaterialRegions::kOutside)
          ++local.outside;
        else
          labels[i] = r;
      }
    };
    auto done = [&](int, const walk::Lane& lane, int32_t cell) {
      if (cell < 0)
        ++local.outside;
      else
        labels[lane.query] = old_labels[cell];
    };
    walk::interleave(P, mesh, next, done, local);
  };
  for_each_query_chunk(n, threads, counters, label_chunk);
  return labels;
}

size_t RegionGrid::memory_bytes() const { return regions_.memory_bytes(); }

}  // namespace ddmesh
