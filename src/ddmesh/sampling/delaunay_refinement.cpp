#include "ddmesh/sampling/delaunay_refinement.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/refine_mesh_3.h>

#include <cmath>
#include <functional>

#include "ddmesh/core/random.hpp"

namespace ddmesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
// Serial: CGAL's parallel refinement inserts in an order that depends on the threads.
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

}  // namespace

std::vector<Vec3> delaunay_refinement_points(const Solid& solid, double spacing, uint64_t seed) {
  namespace params = CGAL::parameters;
  const std::function<int(const K::Point_3&)> label = [&solid](const K::Point_3& p) {
    return solid.contains({p.x(), p.y(), p.z()}) ? 1 : 0;
  };
  auto [lo, hi] = solid.bounding_box();
  lo -= Vec3{spacing, spacing, spacing};
  hi += Vec3{spacing, spacing, spacing};
  // The surface is found by bisection on the segment between two circumcenters of different
  // labels, down to a length of the bound times the box's diagonal: here spacing / 100.
  const double bound = 0.01 * spacing / norm(hi - lo);
  const Domain domain(label, K::Iso_cuboid_3(lo.x, lo.y, lo.z, hi.x, hi.y, hi.z), bound);
  const Criteria criteria(params::facet_angle = 25, params::facet_size = spacing,
                          params::facet_distance = 0.1 * spacing);
  // Start from random points on the surface, about one per 4 h^2, rather than from CGAL's
  // own initial points (random rays from the middle of the box), which miss pieces of a
  // solid that the rays do not hit: a piece then keeps no points and comes out as a blob of
  // the air lattice.
  C3t3 c3t3;
  Tr& tr = c3t3.triangulation();
  const auto weighted = tr.geom_traits().construct_weighted_point_3_object();
  const auto on_surface = domain.index_from_surface_patch_index(Domain::Surface_patch_index(0, 1));
  Rng rng(seed);
  const auto count = uint64_t(std::ceil(solid.area() / (4 * spacing * spacing))) + 20;
  for (uint64_t i = 0; i < count; ++i) {
    const Vec3 p = solid.sample_surface(rng).position;
    const auto v = tr.insert(weighted(K::Point_3(p.x, p.y, p.z)));
    if (v == Tr::Vertex_handle()) continue;
    c3t3.set_dimension(v, 2);
    c3t3.set_index(v, on_surface);
  }
  // No perturbation or exudation: both weight or move vertices, and ddmesh's Delaunay
  // triangulation of the points must be the refinement's.
  CGAL::refine_mesh_3(c3t3, domain, criteria, params::no_perturb(), params::no_exude(),
                      params::manifold());
  std::vector<Vec3> points;
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v)
    points.push_back({v->point().x(), v->point().y(), v->point().z()});
  return points;
}

}  // namespace ddmesh
