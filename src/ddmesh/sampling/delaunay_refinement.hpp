// ddmesh: surface points placed by CGAL's Delaunay refinement (Mesh_3) instead of darts.
#pragma once

#include <cstdint>
#include <vector>

#include "ddmesh/core/vec3.hpp"
#include "ddmesh/shapes/solid.hpp"

namespace ddmesh {

// The vertices of a Delaunay refinement of the solid (CGAL::make_mesh_3 over a labeled domain
// whose label is Solid::contains): facets of size at most `spacing`, at most spacing / 10 from
// the surface, angles at least 25 degrees, and a manifold surface. The refinement labels its
// cells by their circumcenters, as ddmesh does, and finds the surface where those labels
// differ, so ddmesh's own labeling of these points has the refinement's surface. It inserts
// points where the solid is thin or curved until that surface is manifold and close to the
// solid's, so thin parts survive where darts at spacing h break them. Deterministic (serial,
// seeded by `seed`); CGAL's rotor at spacing 1% of its size: 27 k points in about 4 s.
std::vector<Vec3> delaunay_refinement_points(const Solid& solid, double spacing, uint64_t seed);

}  // namespace ddmesh
