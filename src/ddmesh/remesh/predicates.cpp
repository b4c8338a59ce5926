#include "ddmesh/remesh/predicates.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>

namespace ddmesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

Point point(const Vec3& p) { return Point(p.x, p.y, p.z); }

}  // namespace

int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return int(CGAL::orientation(point(a), point(b), point(c), point(d)));
}

bool in_perturbed_sphere(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                         const Vec3& p) {
  const Point p0 = point(a), p1 = point(b), p2 = point(c), p3 = point(d), q = point(p);
  const CGAL::Oriented_side side = CGAL::side_of_oriented_sphere(p0, p1, p2, p3, q);
  if (side != CGAL::ON_ORIENTED_BOUNDARY) return side == CGAL::ON_POSITIVE_SIDE;
  // Cospherical: CGAL's perturbation, the points in lexicographic order, the leading
  // monomials of the perturbed determinant tried from the largest point down (2 suffice).
  const Point* points[5] = {&p0, &p1, &p2, &p3, &q};
  std::sort(points, points + 5, [](const Point* x, const Point* y) {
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

}  // namespace ddmesh
