// ddmesh: the baseline locator of Tychonievich & Jones 2010: CGAL's Delaunay hierarchy.
#pragma once

#include "ddmesh/locate/locator.hpp"

namespace ddmesh {

// Locates with Delaunay_triangulation_3<..., Fast_location>::locate() on the old frame's own
// CGAL triangulation (built with the hierarchy at remesh time, TetMesh::triangulation), no
// hint. Where CGAL reports the point on a facet, edge or vertex, the cell is chosen among
// the incident ones by tetrahedron_contains, so that it answers as every other locator.
// CGAL's locate on a const triangulation keeps its random walk state on the stack
// (Triangulation_3::exact_locate, CGAL 5.5), so concurrent queries are safe.
// Its own orientation tests are not counted: inside_tests counts only the tie-breaks.
class CgalHierarchyLocator final : public PointLocator {
 public:
  void build(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads) override;
  int32_t locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const override;
  size_t memory_bytes() const override { return 0; }  // the triangulation is the mesh's

 private:
  // The cell of the star of `vertex` (found from cell `start`, which holds it) containing q.
  int32_t locate_in_star(Vec3 q, uint32_t vertex, int32_t start, LocateCounters& counters) const;

  const std::vector<Vec3>* positions_ = nullptr;
  const TetMesh* mesh_ = nullptr;
};

}  // namespace ddmesh
