// ddmesh (private): the CGAL triangulation types. Included only by remesh/delaunay.cpp and
// locate/cgal_hierarchy.cpp, the two translation units that instantiate CGAL's
// triangulation templates.
#pragma once

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#ifdef CGAL_LINKED_WITH_TBB
#include <CGAL/Spatial_lock_grid_3.h>
#endif

#include <utility>
#include <vector>

#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

namespace cgal {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
// Vertex info: index of the input point. Cell info: index of the finite cell, -1 if infinite.
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<int32_t, K,
                                                     CGAL::Delaunay_triangulation_cell_base_3<K>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
// CGAL's default, compact point location (no hierarchy): what ddmesh remeshes with.
using CompactDelaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
// With the Delaunay hierarchy (Devillers 2002): what Tychonievich & Jones located with.
using HierarchyDelaunay = CGAL::Delaunay_triangulation_3<K, Tds, CGAL::Fast_location>;
#ifdef CGAL_LINKED_WITH_TBB
// CGAL's parallel insertion (TBB threads, a spatial grid of locks).
using ParallelTds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>;
using ParallelDelaunay =
    CGAL::Delaunay_triangulation_3<K, ParallelTds, CGAL::Default,
                                   CGAL::Spatial_lock_grid_3<CGAL::Tag_priority_blocking>>;
#endif

inline K::Point_3 point(Vec3 p) { return {p.x, p.y, p.z}; }

// positions[first], positions[first + 1], ... as CGAL points, each with its index as info:
// what a triangulation's insert() takes (it sorts them spatially).
inline std::vector<std::pair<K::Point_3, uint32_t>> indexed_points(
    const std::vector<Vec3>& positions, size_t first = 0) {
  std::vector<std::pair<K::Point_3, uint32_t>> out;
  out.reserve(positions.size() - first);
  for (size_t i = first; i < positions.size(); ++i)
    out.emplace_back(point(positions[i]), uint32_t(i));
  return out;
}
}  // namespace cgal

struct CgalTriangulation {
  cgal::HierarchyDelaunay dt;
};

}  // namespace ddmesh
