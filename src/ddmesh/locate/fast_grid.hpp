// ddmesh: grid+, the thesis' compact uniform grid made fast.
#pragma once

#include <array>

#include "ddmesh/locate/locator.hpp"
#include "ddmesh/locate/material_regions.hpp"
#include "ddmesh/locate/uniform_grid.hpp"

namespace ddmesh {

// The compact grid's two arrays C and L (thesis chapter 3.1), with these changes:
// - a small tetrahedron (bounding box over at most kMaxBoxCells grid cells) goes only into
//   the grid cells of its box that are not wholly outside one of its four face planes (a
//   conservative tetrahedron/box overlap test); a large one only into the grid cells of its
//   corners and centroid. The large flat tetrahedra of surface-sampled meshes no longer fill
//   long lists, and the build does a bounded amount of work a tetrahedron;
// - the material regions of the grid (material_regions.hpp, as `region`): a grid cell that
//   lies in one region has no list, and label_all gives its queries the region's label with
//   no inside test; only the grid cells that a surface or hull face may cross have lists;
// - a query that no listed tetrahedron contains walks the mesh (visibility_walk) from its
//   grid cell's seed: the answer stays exact, as a large tetrahedron or the outside is then
//   close by;
// - the four corners of each listed tetrahedron are copied side by side (96 bytes a cell), so
//   an inside test reads one place in memory instead of four;
// - the counting and filling loops run in parallel (atomic counters), each list sorted
//   after, so that the grid is the same whatever the thread count;
// - a default density rho of 1.5, tuned on this machine (docs/performance.md).
class FastGrid final : public PointLocator {
 public:
  explicit FastGrid(double density = 1.5);

  void build(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads) override;
  int32_t locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const override;
  // A query in a grid cell that lies in one material region gets its label, with no test.
  std::vector<Label> label_all(const std::vector<Vec3>& queries, const std::vector<int32_t>& near,
                               const std::vector<Label>& old_labels, int threads,
                               LocateCounters& counters) const override;
  size_t memory_bytes() const override;

  uint64_t list_entries() const { return L_.size(); }

 private:
  template <typename Visit>
  void for_each_overlapped(size_t t, Visit&& visit) const;
  bool listed(uint64_t k) const { return regions_.region(k) == MaterialRegions::kMixed; }

  static constexpr int64_t kMaxBoxCells = 8;  // larger boxes: corner and centroid cells only

  double density_;
  const std::vector<Vec3>* positions_ = nullptr;
  const TetMesh* mesh_ = nullptr;
  UniformGrid grid_;
  std::vector<uint32_t> tets_;                // the tetrahedra in lists, ascending
  std::vector<std::array<Vec3, 4>> corners_;  // their corners
  // C_ and L_: the lists, of indices into tets_ and corners_
  std::vector<uint64_t> C_;  // M + 1 offsets into L
  std::vector<uint32_t> L_;  // tetrahedron lists
  MaterialRegions regions_;  // lists only where a grid cell is mixed
};

}  // namespace ddmesh
