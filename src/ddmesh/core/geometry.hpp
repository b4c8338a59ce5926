// ddmesh: geometric primitives on doubles, with exact predicates where a sign matters.
#pragma once

#include <array>
#include <cmath>

#include "ddmesh/core/vec3.hpp"

namespace ddmesh {

// Vertices of the face of a positively oriented tetrahedron opposite vertex i, ordered so
// that the face's normal (right-hand rule) points out of the tetrahedron.
constexpr int kOutwardFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

namespace detail {
int exact_orientation(Vec3 p, Vec3 q, Vec3 r, Vec3 s);  // CGAL's exact Orientation_3
int perturbation_sign(Vec3 a, Vec3 b, Vec3 c);          // see perturbed_side
}  // namespace detail

// orientation(a, b, c, q) given A = a - q, B = b - q, C = c - q, computed in doubles from the
// same points: det[b-a, c-a, q-a] = -det[A, B, C], filtered with Shewchuk's orient3d bound
// for that form; exact on the points when the filter cannot decide. For callers that test
// one query against several faces sharing vertices, and so subtract q once per vertex.
inline int orientation_from_differences(Vec3 A, Vec3 B, Vec3 C, Vec3 a, Vec3 b, Vec3 c, Vec3 q) {
  const double bc_x = B.y * C.z, cb_x = B.z * C.y;
  const double bc_y = B.z * C.x, cb_y = B.x * C.z;
  const double bc_z = B.x * C.y, cb_z = B.y * C.x;
  const double det = A.x * (bc_x - cb_x) + A.y * (bc_y - cb_y) + A.z * (bc_z - cb_z);
  const double permanent = std::fabs(A.x) * (std::fabs(bc_x) + std::fabs(cb_x)) +
                           std::fabs(A.y) * (std::fabs(bc_y) + std::fabs(cb_y)) +
                           std::fabs(A.z) * (std::fabs(bc_z) + std::fabs(cb_z));
  const double bound = 7.7715611723761027e-16 * permanent;
  if (det > bound) return -1;
  if (-det > bound) return 1;
  return detail::exact_orientation(a, b, c, q);
}

// Sign of det[q-p, r-p, s-p]: +1 when (p, q, r, s) is positively oriented, -1 when negative,
// 0 when coplanar. Exact: a floating-point filter with the error bound of Shewchuk's
// orient3d, then CGAL's exact Orientation_3 when the filter cannot decide.
inline int orientation(Vec3 p, Vec3 q, Vec3 r, Vec3 s) {
  return orientation_from_differences(p - s, q - s, r - s, p, q, r, s);
}

// Sign of the face test "query q lies on the positive side of the oriented plane (a, b, c)",
// i.e. orientation(a, b, c, q), never 0: when q lies exactly on the plane, q is perturbed
// symbolically to q + (e, e^2, e^3) (Edelsbrunner & Muecke 1990, simulation of simplicity).
// Two cells sharing a face see opposite signs, so a point on a shared face, edge or vertex
// belongs to exactly one cell of a triangulation. Requires a, b, c not collinear.
inline int perturbed_side(Vec3 a, Vec3 b, Vec3 c, Vec3 q) {
  if (const int o = orientation(a, b, c, q)) return o;
  return detail::perturbation_sign(a, b, c);
}

// Whether p lies inside the circumsphere of the positively oriented (a, b, c, d), the tie of
// five cospherical points broken by the symbolic perturbation of CGAL's
// Delaunay_triangulation_3::side_of_oriented_sphere (Devillers & Teillaud, "Perturbations for
// Delaunay and weighted Delaunay 3D triangulations", CGTA 44, 2011): the five points
// distinct, a cell of CGAL's Delaunay triangulation never has a point of the triangulation
// inside in this sense.
// Exact (CGAL's side_of_oriented_sphere, then the perturbation's orientations); the remesh's
// local update decides with it exactly as a CGAL rebuild would.
bool in_perturbed_sphere(Vec3 a, Vec3 b, Vec3 c, Vec3 d, Vec3 p);

// Whether p lies inside the circle through a, b, c, the four points in one plane and a, b, c
// not on one line, the tie of four cocircular points broken by the symbolic perturbation of
// CGAL's Delaunay_triangulation_3::coplanar_side_of_bounded_circle (the test of a cell outside
// a flat part of the hull). Exact.
bool in_perturbed_circle(Vec3 a, Vec3 b, Vec3 c, Vec3 p);

// Whether a, b and c lie on one line (the normal of their plane is 0). Exact.
inline bool collinear(Vec3 a, Vec3 b, Vec3 c) { return detail::perturbation_sign(a, b, c) == 0; }

// Whether q lies inside the positively oriented tetrahedron (t0, t1, t2, t3), points on its
// boundary decided by the symbolic perturbation of perturbed_side. Exact.
inline bool tetrahedron_contains(const std::array<Vec3, 4>& t, Vec3 q) {
  // q is inside when it lies behind every outward face, i.e. on the positive side of the
  // face reversed (the side of the opposite vertex).
  for (const auto& f : kOutwardFace)
    if (perturbed_side(t[f[0]], t[f[2]], t[f[1]], q) < 0) return false;
  return true;
}

// Center of the sphere through the four vertices of a tetrahedron (double arithmetic).
Vec3 circumcenter(const std::array<Vec3, 4>& t);

// Signed volume of a tetrahedron, positive when positively oriented.
double signed_volume(const std::array<Vec3, 4>& t);

}  // namespace ddmesh
