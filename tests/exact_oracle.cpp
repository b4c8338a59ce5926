#include "exact_oracle.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <gtest/gtest.h>

namespace exact_oracle {

namespace {

// CGAL's exact (lazily evaluated rational) number type: every sign below is exact.
using FT = CGAL::Exact_predicates_exact_constructions_kernel::FT;

struct Point {
  FT x, y, z;
};

Point exact(Vec3 p) { return {FT(p.x), FT(p.y), FT(p.z)}; }

// det[q-p, r-p, s-p], exactly.
FT determinant(const Point& p, const Point& q, const Point& r, const Point& s) {
  const FT ax = q.x - p.x, ay = q.y - p.y, az = q.z - p.z;
  const FT bx = r.x - p.x, by = r.y - p.y, bz = r.z - p.z;
  const FT cx = s.x - p.x, cy = s.y - p.y, cz = s.z - p.z;
  return ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
}

int sign_of(const FT& v) { return int(CGAL::sign(v)); }

// D_i(x): the determinant of t with vertex i replaced by x.
FT replaced(std::array<Point, 4> t, int i, const Point& x) {
  t[i] = x;
  return determinant(t[0], t[1], t[2], t[3]);
}

// Sign of D_i(q + (e, e^2, e^3)) for an infinitesimal e > 0.
int perturbed_sign(const std::array<Point, 4>& t, int i, const Point& q) {
  const FT at_q = replaced(t, i, q);
  if (const int s = sign_of(at_q)) return s;
  // D_i is affine, so its derivative along an axis is D_i(q + axis) - D_i(q) = D_i(q + axis).
  const FT one(1);
  for (const Point& moved :
       {Point{q.x + one, q.y, q.z}, Point{q.x, q.y + one, q.z}, Point{q.x, q.y, q.z + one}})
    if (const int s = sign_of(replaced(t, i, moved))) return s;
  return 0;  // a degenerate face: no direction leaves its plane
}

}  // namespace

int orientation(Vec3 p, Vec3 q, Vec3 r, Vec3 s) {
  return sign_of(determinant(exact(p), exact(q), exact(r), exact(s)));
}

int naive_orientation(Vec3 p, Vec3 q, Vec3 r, Vec3 s) {
  const Vec3 A = p - s, B = q - s, C = r - s;
  const double det =
      A.x * (B.y * C.z - B.z * C.y) + A.y * (B.z * C.x - B.x * C.z) + A.z * (B.x * C.y - B.y * C.x);
  return det > 0 ? -1 : (det < 0 ? 1 : 0);
}

bool contains(const std::array<Vec3, 4>& t, Vec3 q) {
  const std::array<Point, 4> e = {exact(t[0]), exact(t[1]), exact(t[2]), exact(t[3])};
  const Point eq = exact(q);
  for (int i = 0; i < 4; ++i)
    if (perturbed_sign(e, i, eq) <= 0) return false;
  return true;
}

Locator::Locator(const std::vector<Vec3>& positions, const ddmesh::TetMesh& mesh)
    : positions_(positions), mesh_(mesh), boxes_(mesh.size()) {
  for (size_t c = 0; c < mesh.size(); ++c) {
    const auto& v = mesh.cells[c];
    Vec3 lo = positions[v[0]], hi = lo;
    for (int i = 1; i < 4; ++i) {
      lo = min(lo, positions[v[i]]);
      hi = max(hi, positions[v[i]]);
    }
    boxes_[c] = {lo, hi};
  }
}

std::vector<int32_t> Locator::containing(Vec3 q) const {
  std::vector<int32_t> cells;
  for (size_t c = 0; c < boxes_.size(); ++c) {
    const auto& [lo, hi] = boxes_[c];
    if (q.x < lo.x || q.y < lo.y || q.z < lo.z || q.x > hi.x || q.y > hi.y || q.z > hi.z) continue;
    const auto& v = mesh_.cells[c];
    const auto& P = positions_;
    if (contains({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, q)) cells.push_back(int32_t(c));
  }
  return cells;
}

int32_t Locator::locate(Vec3 q) const {
  const auto cells = containing(q);
  EXPECT_LE(cells.size(), 1u) << "cells overlap at " << q.x << " " << q.y << " " << q.z;
  return cells.empty() ? -1 : cells[0];
}

}  // namespace exact_oracle
