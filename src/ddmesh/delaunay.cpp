#include "ddmesh/delaunay.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <string>

#include "ddmesh/error.hpp"

namespace ddmesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<int32_t, K,
                                                     CGAL::Delaunay_triangulation_cell_base_3<K>>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;

}  // namespace

Tetrahedralization delaunay_tetrahedralize(const std::vector<Vec3>& positions) {
  std::vector<std::pair<K::Point_3, uint32_t>> input;
  input.reserve(positions.size());
  for (size_t i = 0; i < positions.size(); ++i)
    input.emplace_back(K::Point_3(positions[i].x, positions[i].y, positions[i].z),
                       static_cast<uint32_t>(i));
  Delaunay dt(input.begin(), input.end());  // spatially sorted insertion
  if (dt.dimension() < 3) {
    if (positions.size() < 4)
      throw InputError("a tetrahedral mesh needs at least 4 points, got " +
                       std::to_string(positions.size()));
    throw InputError("all " + std::to_string(positions.size()) + " points lie in one " +
                     (dt.dimension() == 2 ? "plane" : "line or point") +
                     ": a tetrahedral mesh needs 4 points not in one plane");
  }

  Tetrahedralization out;
  out.kept.reserve(dt.number_of_vertices());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    out.kept.push_back(v->info());
  std::sort(out.kept.begin(), out.kept.end());
  std::vector<uint32_t> compact(positions.size(), UINT32_MAX);
  for (size_t i = 0; i < out.kept.size(); ++i) compact[out.kept[i]] = static_cast<uint32_t>(i);

  int32_t n = 0;
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) c->info() = n++;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    if (dt.is_infinite(c)) c->info() = -1;

  TetMesh& mesh = out.mesh;
  mesh.cells.resize(n);
  mesh.neighbors.resize(n);
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    const int32_t id = c->info();
    for (int i = 0; i < 4; ++i) {
      mesh.cells[id][i] = compact[c->vertex(i)->info()];
      mesh.neighbors[id][i] = c->neighbor(i)->info();
    }
  }
  return out;
}

}  // namespace ddmesh
