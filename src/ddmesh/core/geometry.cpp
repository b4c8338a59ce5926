#include "ddmesh/core/geometry.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>

namespace ddmesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// Sign of det[b-a, c-a] of three points in the plane, exact (CGAL's filtered Orientation_2).
int exact_orientation_2(double ax, double ay, double bx, double by, double cx, double cy) {
  const auto o = CGAL::orientation(K::Point_2(ax, ay), K::Point_2(bx, by), K::Point_2(cx, cy));
  return o == CGAL::POSITIVE ? 1 : (o == CGAL::NEGATIVE ? -1 : 0);
}

}  // namespace

namespace detail {

int exact_orientation(Vec3 p, Vec3 q, Vec3 r, Vec3 s) {
  const auto o = CGAL::orientation(K::Point_3(p.x, p.y, p.z), K::Point_3(q.x, q.y, q.z),
                                   K::Point_3(r.x, r.y, r.z), K::Point_3(s.x, s.y, s.z));
  return o == CGAL::POSITIVE ? 1 : (o == CGAL::NEGATIVE ? -1 : 0);
}

int perturbation_sign(Vec3 a, Vec3 b, Vec3 c) {
  // orientation(a,b,c,q) = (q - a) . n with n = (b - a) x (c - a); moving q by (e, e^2, e^3)
  // adds e n.x + e^2 n.y + e^3 n.z, whose sign is that of the first non-zero component of n.
  // Each component is a 2D orientation of the face projected on a coordinate plane.
  if (const int nx = exact_orientation_2(a.y, a.z, b.y, b.z, c.y, c.z)) return nx;
  if (const int ny = exact_orientation_2(a.z, a.x, b.z, b.x, c.z, c.x)) return ny;
  return exact_orientation_2(a.x, a.y, b.x, b.y, c.x, c.y);
}

}  // namespace detail

Vec3 circumcenter(const std::array<Vec3, 4>& t) {
  // c = p0 + (|a|^2 (b x c) + |b|^2 (c x a) + |c|^2 (a x b)) / (2 a . (b x c)),
  // with a, b, c the edges from p0.
  const Vec3 a = t[1] - t[0], b = t[2] - t[0], c = t[3] - t[0];
  const Vec3 bc = cross(b, c);
  const double denom = 2.0 * dot(a, bc);
  const Vec3 num = dot(a, a) * bc + dot(b, b) * cross(c, a) + dot(c, c) * cross(a, b);
  return t[0] + num / denom;
}

double signed_volume(const std::array<Vec3, 4>& t) {
  return dot(t[1] - t[0], cross(t[2] - t[0], t[3] - t[0])) / 6.0;
}

bool in_perturbed_sphere(Vec3 a, Vec3 b, Vec3 c, Vec3 d, Vec3 p) {
  const auto P = [](Vec3 v) { return K::Point_3(v.x, v.y, v.z); };
  const K::Point_3 p0 = P(a), p1 = P(b), p2 = P(c), p3 = P(d), q = P(p);
  const CGAL::Oriented_side side = CGAL::side_of_oriented_sphere(p0, p1, p2, p3, q);
  if (side != CGAL::ON_ORIENTED_BOUNDARY) return side == CGAL::ON_POSITIVE_SIDE;
  // Cospherical: CGAL's perturbation, the points in lexicographic order, the leading
  // monomials of the perturbed determinant tried from the largest point down (2 suffice).
  const K::Point_3* points[5] = {&p0, &p1, &p2, &p3, &q};
  std::sort(points, points + 5, [](const K::Point_3* x, const K::Point_3* y) {
    return CGAL::compare_xyz(*x, *y) == CGAL::SMALLER;
  });
  for (int i = 4; i > 2; --i) {
    if (points[i] == &q) return false;
    CGAL::Orientation o = CGAL::COPLANAR;
    if (points[i] == &p3) o = CGAL::orientation(p0, p1, p2, q);
    if (points[i] == &p2) o = CGAL::orientation(p0, p1, q, p3);
    if (points[i] == &p1) o = CGAL::orientation(p0, q, p2, p3);
    if (points[i] == &p0) o = CGAL::orientation(q, p1, p2, p3);
    if (o != CGAL::COPLANAR) return o == CGAL::POSITIVE;
  }
  return false;  // not reached for distinct points with a, b, c, d not coplanar
}

bool in_perturbed_circle(Vec3 a, Vec3 b, Vec3 c, Vec3 p) {
  const auto P = [](Vec3 v) { return K::Point_3(v.x, v.y, v.z); };
  const K::Point_3 p0 = P(a), p1 = P(b), p2 = P(c), q = P(p);
  const CGAL::Bounded_side side = CGAL::coplanar_side_of_bounded_circle(p0, p1, p2, q);
  if (side != CGAL::ON_BOUNDARY) return side == CGAL::ON_BOUNDED_SIDE;
  // Cocircular: CGAL's perturbation, the leading monomial of the perturbed determinant, that
  // of the lexicographically largest point. Its coefficient is never 0 (no three of four
  // distinct cocircular points lie on one line), so it decides, taken relative to the circle's
  // own orientation.
  const K::Point_3* largest = &q;
  for (const K::Point_3* x : {&p0, &p1, &p2})
    if (CGAL::compare_xyz(*x, *largest) == CGAL::LARGER) largest = x;
  if (largest == &q) return false;
  const int o = int(largest == &p2   ? CGAL::coplanar_orientation(p0, p1, q)
                    : largest == &p1 ? CGAL::coplanar_orientation(p0, q, p2)
                                     : CGAL::coplanar_orientation(q, p1, p2));
  return o * int(CGAL::coplanar_orientation(p0, p1, p2)) > 0;
}

}  // namespace ddmesh
