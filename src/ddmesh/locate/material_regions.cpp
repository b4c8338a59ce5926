#include "ddmesh/locate/material_regions.hpp"

#include <omp.h>

#include <algorithm>

#include "ddmesh/locate/interleaved_walk.hpp"

namespace ddmesh {

void MaterialRegions::build(const std::vector<Vec3>& P, const TetMesh& mesh,
                            const UniformGrid& grid, int threads) {
  seeds_.clear();
  region_.clear();
  if (mesh.size() == 0) return;
  const uint64_t m = grid.cell_count();
  // Sized, then filled in parallel (resizing to the size of the last build writes nothing).
  seeds_.resize(m);
  region_.resize(m);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (uint64_t k = 0; k < m; ++k) {
    seeds_[k] = -1;
    region_[k] = kUnknown;
  }
  mark_surface_faces(P, mesh, grid, threads);
  if (mesh.labels.size() != mesh.size()) region_.assign(m, kMixed);
  fill(P, mesh, grid, threads);
}

void MaterialRegions::mark_surface_faces(const std::vector<Vec3>& P, const TetMesh& mesh,
                                         const UniformGrid& grid, int threads) {
  const int64_t n = int64_t(mesh.size());
  // In an unlabeled mesh every face counts (for the seeds; build() then marks every grid cell
  // mixed).
  const bool labeled = mesh.labels.size() == mesh.size();
  const Label* labels = mesh.labels.data();
  // The grid coordinates of each surface or hull face's bounding box, with the face's cell.
  std::vector<std::vector<FaceBox>> found(static_cast<size_t>(threads));
#pragma omp parallel num_threads(threads)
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
          box.lo[axis] = int32_t(grid.coordinate(lo[axis], axis));
          box.hi[axis] = int32_t(grid.coordinate(hi[axis], axis));
        }
        boxes.push_back(box);
      }
    }
  }
  // Mark the grid cells each face may meet, and seed them with the highest-numbered cell of
  // such a face (the highest, so that the seeds do not depend on the threads). Each thread
  // marks the faces' parts in its own z range.
  const int64_t layers = grid.res[2];
#pragma omp parallel num_threads(threads)
  {
    const int64_t t = omp_get_thread_num(), team = omp_get_num_threads();
    const int64_t from = layers * t / team, to = layers * (t + 1) / team;
    for (const auto& boxes : found)
      for (const FaceBox& box : boxes) {
        const int64_t z0 = std::max<int64_t>(box.lo[2], from);
        const int64_t z1 = std::min<int64_t>(box.hi[2], to - 1);
        for (int64_t z = z0; z <= z1; ++z)
          for (int64_t y = box.lo[1]; y <= box.hi[1]; ++y)
            for (int64_t x = box.lo[0]; x <= box.hi[0]; ++x) {
              const uint64_t k = grid.index(x, y, z);
              region_[k] = kMixed;
              seeds_[k] = std::max(seeds_[k], box.cell);
            }
      }
  }
}

void MaterialRegions::fill(const std::vector<Vec3>& P, const TetMesh& mesh, const UniformGrid& grid,
                           int threads) {
  // Slabs of a fixed number of z layers, in parallel; within a slab in index order, each grid
  // cell takes what its x, y or z predecessor in the slab has: a seed where it has none of its
  // own, a region where both are unmarked. A region no predecessor gives is found by walking
  // from the seed to the grid cell's center.
  const auto& res = grid.res;
  const int64_t row = res[0], plane = res[0] * res[1];
  constexpr int64_t kSlab = 4;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int64_t z0 = 0; z0 < res[2]; z0 += kSlab) {
    const int64_t z1 = std::min(res[2], z0 + kSlab);
    const uint64_t begin = grid.index(0, 0, z0), end = grid.index(0, 0, z1);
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
          const uint64_t k = grid.index(x, y, z);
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
            const Vec3 center = grid.center(x, y, z);
            if (grid.index(center) != k) {  // rounding put the center elsewhere
              r = kMixed;
              continue;
            }
            const int32_t cell = visibility_walk(P, mesh, center, seeds_[k], ignored).cell;
            r = cell < 0 ? kOutside : mesh.labels[cell] >= 0 ? mesh.labels[cell] : kMixed;
          }
        }
  }
}

double MaterialRegions::known_fraction() const {
  if (region_.empty()) return 0;
  return double(
             std::count_if(region_.begin(), region_.end(), [](int32_t r) { return r != kMixed; })) /
         double(region_.size());
}

}  // namespace ddmesh
