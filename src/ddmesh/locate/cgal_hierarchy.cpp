#include "ddmesh/locate/cgal_hierarchy.hpp"

#include <stdexcept>

#include "ddmesh/cgal_triangulation.hpp"
#include "ddmesh/geometry.hpp"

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
  const DT::Cell_handle c = dt.locate(cgal::K::Point_3(q.x, q.y, q.z), lt, li, lj);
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
    dt.incident_cells(c->vertex(li), std::back_inserter(candidates));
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

}  // namespace ddmesh
