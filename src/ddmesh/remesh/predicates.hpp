// ddmesh: the exact predicates of CGAL's Delaunay triangulation, on ddmesh's points, for code
// that must decide exactly as a CGAL rebuild would.
#pragma once

#include "ddmesh/vec3.hpp"

namespace ddmesh {

// The sign of the orientation of (a, b, c, d): +1 when d is on the positive side of the plane
// through a, b, c (a cell of a TetMesh is positive), 0 when coplanar, -1 otherwise
// (CGAL's filtered exact predicate, Exact_predicates_inexact_constructions_kernel).
int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Whether p lies inside the circumsphere of the positively oriented (a, b, c, d), the tie of
// five cospherical points broken by the symbolic perturbation of CGAL's
// Delaunay_triangulation_3::side_of_oriented_sphere (Devillers & Teillaud, "Perturbations for
// Delaunay and weighted Delaunay 3D triangulations", CGTA 44, 2011): the five points
// distinct, a cell of CGAL's Delaunay triangulation never has a point of the triangulation
// inside in this sense.
bool in_perturbed_sphere(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& p);

}  // namespace ddmesh
