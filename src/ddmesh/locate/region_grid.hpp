// ddmesh: the region grid: grid cells that lie inside one material region know its label, so
// most queries are labeled without locating their mesh cell; the others walk.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/locate/locator.hpp"
#include "ddmesh/locate/uniform_grid.hpp"

namespace ddmesh {

// A uniform grid of about M = density * N grid cells over the old mesh (N cells), each with
// - a seed: a mesh cell whose centroid lies in the grid cell (or a neighbor's seed), from
//   which a visibility walk to a query in the grid cell starts (jump and walk without walks
//   at build time);
// - a region: the label of the material region that wholly contains the grid cell, or
//   "outside" when it is wholly outside the hull, or "mixed" when a surface face (between
//   cells of different labels) or a hull face may cross it.
//
// Why a region is exact. A grid cell is the set of points that the grid's coordinate maps to
// it: a box, as the mapping is monotone per axis under rounding (uniform_grid.hpp). A face
// is marked into every grid cell between the grid coordinates of its bounding box, which
// includes every grid cell the closed face meets. So no surface or hull face meets an
// unmarked grid cell, and a segment inside it never crosses one: every point of it, on a
// face, edge or vertex or not, lies in cells of one label, or outside the hull; the label is
// that of any point of it, found once by a walk, and passes on to an unmarked neighbor (two
// neighbors make a box too). A query in a mixed grid cell walks, exactly as `walk` does.
// label_all gives the same labels as locating every query; locate() and locate_all() walk.
class RegionGrid final : public PointLocator {
 public:
  explicit RegionGrid(double density = 2);

  void build(const std::vector<Vec3>& positions, const TetMesh& mesh) override;
  int32_t locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const override;
  std::vector<int32_t> locate_all(const std::vector<Vec3>& queries,
                                  const std::vector<int32_t>& near, int threads,
                                  LocateCounters& counters) const override;
  std::vector<Label> label_all(const std::vector<Vec3>& queries, const std::vector<int32_t>& near,
                               const std::vector<Label>& old_labels, int threads,
                               LocateCounters& counters) const override;
  size_t memory_bytes() const override;

  // The fraction of grid cells whose region is known (not mixed).
  double known_fraction() const;

 private:
  static constexpr int32_t kOutside = -1, kMixed = -2, kUnknown = -3;
  struct FaceBox {  // a face's bounding box in grid coordinates, and its cell
    int32_t cell;
    std::array<int32_t, 3> lo, hi;
  };
  void mark_surface_faces(const std::vector<Vec3>& P, const TetMesh& mesh);
  void fill(const std::vector<Vec3>& P, const TetMesh& mesh);

  double density_;
  const std::vector<Vec3>* positions_ = nullptr;
  const TetMesh* mesh_ = nullptr;
  UniformGrid grid_;
  std::vector<int32_t> seeds_;   // per grid cell, the mesh cell a walk starts from
  std::vector<int32_t> region_;  // per grid cell, a label (>= 0), kOutside or kMixed
};

}  // namespace ddmesh
