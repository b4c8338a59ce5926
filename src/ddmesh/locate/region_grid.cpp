#include "ddmesh/locate/region_grid.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "ddmesh/error.hpp"
#include "ddmesh/locate/interleaved_walk.hpp"

namespace ddmesh {

RegionGrid::RegionGrid(double density) : density_(density) {
  if (!(density > 0) || !std::isfinite(density))
    throw InputError("the region grid's density must be a positive number");
}

void RegionGrid::build(const std::vector<Vec3>& P, const TetMesh& mesh) {
  positions_ = &P;
  mesh_ = &mesh;
  seeds_.clear();
  region_.clear();
  const int64_t n = int64_t(mesh.size());
  if (n == 0) return;
  grid_ = UniformGrid::around(P, density_ * double(n));
  const uint64_t m = grid_.cell_count();
  check_locator_memory(double(m) * 2 * sizeof(int32_t),
                       "the region grid of " + std::to_string(m) + " cells");
  seeds_.assign(m, -1);
  region_.assign(m, kUnknown);
  mark_surface_faces(P, mesh);
  if (mesh.labels.size() != mesh.size()) region_.assign(m, kMixed);
  fill(P, mesh);
}

void RegionGrid::mark_surface_faces(const std::vector<Vec3>& P, const TetMesh& mesh) {
  const int64_t n = int64_t(mesh.size());
  // In an unlabeled mesh every face counts (for the seeds; build() then marks every grid cell
  // mixed, and every query walks).
  const bool labeled = mesh.labels.size() == mesh.size();
  const Label* labels = mesh.labels.data();
  // The grid coordinates of each surface or hull face's bounding box, with the face's cell.
  std::vector<std::vector<FaceBox>> found(omp_get_max_threads());
#pragma omp parallel
  {
    std::vector<FaceBox>& boxes = found[size_t(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (int64_t c = 0; c < n; ++c) {
      // Which faces are on a surface (each once, from its lower-numbered cell) or on the
      // hull. Without branches: whether a neighbor is numbered higher is a coin toss.
      const auto nb = mesh.neighbors[c];
      const Label own = labeled ? labels[c] : 0;
      unsigned faces = 0;
      for (int i = 0; i < 4; ++i) {
        const int32_t other = nb[i];
        const unsigned differs = !labeled || labels[other > 0 ? other : 0] != own;
        faces |= (unsigned(other < 0) | (unsigned(other > c) & differs)) << i;
      }
      if (!faces) continue;
      const auto& v = mesh.cells[c];
      for (int i = 0; i < 4; ++i) {
        if (!(faces >> i & 1)) continue;
        const Vec3 a = P[v[(i + 1) % 4]], b = P[v[(i + 2) % 4]], d = P[v[(i + 3) % 4]];
        const Vec3 lo = min(min(a, b), d), hi = max(max(a, b), d);
        FaceBox box{int32_t(c), {}, {}};
        for (int axis = 0; axis < 3; ++axis) {
          box.lo[axis] = int32_t(grid_.coordinate(lo[axis], axis));
          box.hi[axis] = int32_t(grid_.coordinate(hi[axis], axis));
        }
        boxes.push_back(box);
      }
    }
  }
  // Mark the grid cells each face may meet, and seed them with the highest-numbered cell of
  // such a face (the highest, so that the seeds do not depend on the threads). Each thread
  // marks the faces' parts in its own z range.
  const int64_t layers = grid_.res[2];
#pragma omp parallel
  {
    const int64_t t = omp_get_thread_num(), threads = omp_get_num_threads();
    const int64_t from = layers * t / threads, to = layers * (t + 1) / threads;
    for (const auto& boxes : found)
      for (const FaceBox& box : boxes) {
        const int64_t z0 = std::max<int64_t>(box.lo[2], from);
        const int64_t z1 = std::min<int64_t>(box.hi[2], to - 1);
        for (int64_t z = z0; z <= z1; ++z)
          for (int64_t y = box.lo[1]; y <= box.hi[1]; ++y)
            for (int64_t x = box.lo[0]; x <= box.hi[0]; ++x) {
              const uint64_t k = grid_.index(x, y, z);
              region_[k] = kMixed;
              seeds_[k] = std::max(seeds_[k], box.cell);
            }
      }
  }
}

void RegionGrid::fill(const std::vector<Vec3>& P, const TetMesh& mesh) {
  // Slabs of a fixed number of z layers, in parallel; within a slab in index order, each grid
  // cell takes what its x, y or z predecessor in the slab has: a seed where it has none of its
  // own, a region where both are unmarked. A region no predecessor gives is found by walking
  // from the seed to the grid cell's center.
  const auto& res = grid_.res;
  const int64_t row = res[0], plane = res[0] * res[1];
  constexpr int64_t kSlab = 8;
#pragma omp parallel for schedule(dynamic, 1)
  for (int64_t z0 = 0; z0 < res[2]; z0 += kSlab) {
    const int64_t z1 = std::min(res[2], z0 + kSlab);
    const uint64_t begin = grid_.index(0, 0, z0), end = grid_.index(0, 0, z1);
    int32_t first = 0;  // a seed for the slab's first grid cells, if they have none
    for (uint64_t k = begin; k < end; ++k)
      if (seeds_[k] >= 0) {
        first = seeds_[k];
        break;
      }
    LocateCounters ignored;
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = 0; y < res[1]; ++y)
        for (int64_t x = 0; x < res[0]; ++x) {
          const uint64_t k = grid_.index(x, y, z);
          const bool has_x = x > 0, has_y = y > 0, has_z = z > z0;
          if (seeds_[k] < 0)
            seeds_[k] = has_x   ? seeds_[k - 1]
                        : has_y ? seeds_[k - row]
                        : has_z ? seeds_[k - plane]
                                : first;
          int32_t& r = region_[k];
          if (r != kUnknown) continue;
          if (has_x && region_[k - 1] != kMixed) {
            r = region_[k - 1];
          } else if (has_y && region_[k - row] != kMixed) {
            r = region_[k - row];
          } else if (has_z && region_[k - plane] != kMixed) {
            r = region_[k - plane];
          } else {
            const Vec3 center = grid_.center(x, y, z);
            if (grid_.index(center) != k) {  // rounding put the center elsewhere
              r = kMixed;
              continue;
            }
            const int32_t cell = visibility_walk(P, mesh, center, seeds_[k], ignored).cell;
            r = cell < 0 ? kOutside : mesh.labels[cell] >= 0 ? mesh.labels[cell] : kMixed;
          }
        }
  }
}

int32_t RegionGrid::locate(Vec3 q, int32_t, LocateCounters& counters) const {
  if (seeds_.empty() || !is_finite(q)) return -1;
  return visibility_walk(*positions_, *mesh_, q, seeds_[grid_.index(q)], counters).cell;
}

std::vector<int32_t> RegionGrid::locate_all(const std::vector<Vec3>& queries,
                                            const std::vector<int32_t>&, int threads,
                                            LocateCounters& counters) const {
  if (seeds_.empty()) return std::vector<int32_t>(queries.size(), -1);
  return walk::locate_by_walks(*positions_, *mesh_, queries, threads, counters,
                               [&](Vec3 q, int64_t) { return seeds_[grid_.index(q)]; });
}

std::vector<Label> RegionGrid::label_all(const std::vector<Vec3>& queries,
                                         const std::vector<int32_t>& near,
                                         const std::vector<Label>& old_labels, int threads,
                                         LocateCounters& counters) const {
  if (seeds_.empty()) return PointLocator::label_all(queries, near, old_labels, threads, counters);
  const int64_t n = int64_t(queries.size());
  std::vector<Label> labels(n, kAir);
  const auto& P = *positions_;
  const auto& mesh = *mesh_;
  constexpr int64_t kChunk = 4096;
  uint64_t tests = 0, steps = 0, outside = 0, by_region = 0;
#pragma omp parallel num_threads(threads) reduction(+ : tests, steps, outside, by_region)
  {
    LocateCounters local;
#pragma omp for schedule(dynamic, 1)
    for (int64_t begin = 0; begin < n; begin += kChunk) {
      const int64_t end = std::min(n, begin + kChunk);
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
          const int32_t r = region_[k];
          if (r == kMixed) {
            walk::start(lane, i++, q, seeds_[k], mesh);
            return;
          }
          ++local.by_region;
          if (r == kOutside)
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
    }
    tests += local.inside_tests;
    steps += local.walk_steps;
    outside += local.outside;
    by_region += local.by_region;
  }
  counters.inside_tests += tests;
  counters.walk_steps += steps;
  counters.outside += outside;
  counters.by_region += by_region;
  return labels;
}

size_t RegionGrid::memory_bytes() const {
  return (seeds_.capacity() + region_.capacity()) * sizeof(int32_t);
}

double RegionGrid::known_fraction() const {
  if (region_.empty()) return 0;
  return double(
             std::count_if(region_.begin(), region_.end(), [](int32_t r) { return r != kMixed; })) /
         double(region_.size());
}

}  // namespace ddmesh
