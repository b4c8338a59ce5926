#include "ddmesh/locate/cgal_hierarchy.hpp"

#include <algorithm>
#include <stdexcept>

#include "ddmesh/core/cgal_triangulation.hpp"
#include "ddmesh/core/geometry.hpp"

namespace ddmesh {

void CgalHierarchyLocator::build(const std::vector<Vec3>& positions, const TetMesh& mesh, int) {
  if (!mesh.triangulation)
    throw std::logic_error(
        "the cgal locator needs the mesh's CGAL triangulation: remesh keeping the hierarchy");
  positions_ = &positions;
  mesh_ = &mesh;
}

int32_t CgalHierarchyLocator::locate(Vec3 q, int32_t, LocateCounters& counters) const {
  const auto& dt = mesh_->triangulation->dt;
  using DT = cgal::HierarchyDelaunay;
  DT::Locate_type lt;
  int li, lj;
  const DT::Cell_handle c = dt.locate(cgal::point(q), lt, li, lj);
  if (lt == DT::CELL) return c->info();
  if (lt == DT::OUTSIDE_CONVEX_HULL || lt == DT::OUTSIDE_AFFINE_HULL) return -1;

  // q lies on a facet, an edge or a vertex: the incident cells are the candidates.
  std::vector<DT::Cell_handle> candidates;
  if (lt == DT::FACET) {
    candidates = {c, c->neighbor(li)};
  } else if (lt == DT::EDGE) {
    const auto first = dt.incident_cells(c, li, lj);
    auto circ = first;
    do candidates.push_back(circ);
    while (++circ != first);
  } else {
    // On a vertex: its star, gathered over the flat mesh. CGAL's incident_cells marks the
    // cells it visits in the triangulation itself, a data race between concurrent queries.
    const DT::Cell_handle finite = c->info() >= 0 ? c : c->neighbor(c->index(dt.infinite_vertex()));
    return locate_in_star(q, c->vertex(li)->info(), finite->info(), counters);
  }
  const auto& P = *positions_;
  for (const auto& cell : candidates) {
    if (cell->info() < 0) continue;  // infinite
    const auto& v = mesh_->cells[cell->info()];
    ++counters.inside_tests;
    if (tetrahedron_contains({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, q)) return cell->info();
  }
  return -1;
}

int32_t CgalHierarchyLocator::locate_in_star(Vec3 q, uint32_t vertex, int32_t start,
                                             LocateCounters& counters) const {
  const auto& P = *positions_;
  std::vector<int32_t> star{start};  // cells holding `vertex`, joined across faces holding it
  for (size_t k = 0; k < star.size(); ++k) {
    const auto& v = mesh_->cells[star[k]];
    ++counters.inside_tests;
    if (tetrahedron_contains({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, q)) return star[k];
    for (int i = 0; i < 4; ++i) {
      const int32_t n = mesh_->neighbors[star[k]][i];
      if (v[i] != vertex && n >= 0 && std::find(star.begin(), star.end(), n) == star.end())
        star.push_back(n);
    }
  }
  return -1;
}

}  // namespace ddmesh
