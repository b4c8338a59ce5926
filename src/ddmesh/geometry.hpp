// ddmesh: geometric primitives on doubles, with exact predicates where a sign matters.
#pragma once

#include <array>

#include "ddmesh/vec3.hpp"

namespace ddmesh {

// Vertices of the face of a positively oriented tetrahedron opposite vertex i, ordered so
// that the face's normal (right-hand rule) points out of the tetrahedron.
constexpr int kOutwardFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

// Sign of det[q-p, r-p, s-p]: +1 when (p, q, r, s) is positively oriented, -1 when negative,
// 0 when coplanar. Exact: a floating-point filter with the error bound of Shewchuk's
// orient3d, then CGAL's exact Orientation_3 when the filter cannot decide.
int orientation(Vec3 p, Vec3 q, Vec3 r, Vec3 s);

// Sign of the face test "query q lies on the positive side of the oriented plane (a, b, c)",
// i.e. orientation(a, b, c, q), never 0: when q lies exactly on the plane, q is perturbed
// symbolically to q + (e, e^2, e^3) (Edelsbrunner & Muecke 1990, simulation of simplicity).
// Two cells sharing a face see opposite signs, so a point on a shared face, edge or vertex
// belongs to exactly one cell of a triangulation. Requires a, b, c not collinear.
int perturbed_side(Vec3 a, Vec3 b, Vec3 c, Vec3 q);

// Whether q lies inside the positively oriented tetrahedron (t0, t1, t2, t3), points on its
// boundary decided by the symbolic perturbation of perturbed_side. Exact.
bool tetrahedron_contains(const std::array<Vec3, 4>& t, Vec3 q);

// Center of the sphere through the four vertices of a tetrahedron (double arithmetic).
Vec3 circumcenter(const std::array<Vec3, 4>& t);

// Signed volume of a tetrahedron, positive when positively oriented.
double signed_volume(const std::array<Vec3, 4>& t);

}  // namespace ddmesh
