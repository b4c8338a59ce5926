// ddmesh: material regions on a uniform grid: which grid cells lie wholly inside one
// material region of a labeled mesh, or wholly outside its hull.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/locate/uniform_grid.hpp"

namespace ddmesh {

// For every grid cell of a uniform grid over a labeled mesh:
// - a region: the label of the material region that wholly contains the grid cell, or
//   kOutside when it is wholly outside the hull, or kMixed when a surface face (between cells
//   of different labels) or a hull face may cross it;
// - a seed: a mesh cell near the grid cell, where a visibility walk to a point in it starts:
//   in a mixed grid cell the cell of a face that crosses it, elsewhere a neighbor's seed.
//
// Why a region is exact. A grid cell is the set of points that the grid's coordinate maps to
// it: a box, as the mapping is monotone per axis under rounding (uniform_grid.hpp). A face
// is marked into every grid cell between the grid coordinates of its bounding box, which
// includes every grid cell the closed face meets. So no surface or hull face meets an
// unmarked grid cell, and a segment inside it never crosses one: every point of it, on a
// face, edge or vertex or not, lies in cells of one label, or outside the hull. That label is
// the one of any point of it, found once by a walk to its center, and passes on to an
// unmarked neighbor (two neighbors make a box too).
class MaterialRegions {
 public:
  static constexpr int32_t kOutside = -1, kMixed = -2;

  // The regions and seeds of `grid`'s cells over the mesh (positions P), on `threads`
  // threads (at least 1; they do not change the result). An unlabeled mesh, or a negative
  // label, gives mixed grid cells.
  void build(const std::vector<Vec3>& P, const TetMesh& mesh, const UniformGrid& grid, int threads);

  int32_t region(uint64_t k) const { return region_[k]; }  // a label (>= 0), kOutside, kMixed
  int32_t seed(uint64_t k) const { return seeds_[k]; }
  bool empty() const { return seeds_.empty(); }
  double known_fraction() const;  // the fraction of grid cells that are not mixed
  size_t memory_bytes() const { return (seeds_.capacity() + region_.capacity()) * 4; }

 private:
  static constexpr int32_t kUnknown = -3;
  struct FaceBox {  // a face's bounding box in grid coordinates, and its cell
    int32_t cell;
    std::array<int32_t, 3> lo, hi;
  };
  void mark_surface_faces(const std::vector<Vec3>& P, const TetMesh& mesh, const UniformGrid& grid,
                          int threads);
  void fill(const std::vector<Vec3>& P, const TetMesh& mesh, const UniformGrid& grid, int threads);

  std::vector<int32_t> seeds_;   // per grid cell
  std::vector<int32_t> region_;  // per grid cell
};

}  // namespace ddmesh
