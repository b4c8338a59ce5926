// ddmesh: the generalized winding number of an oriented triangle soup (Jacobson, Kavan and
// Sorkine-Hornung 2013): inside and outside of meshes with holes, self-intersections and
// overlapping parts, decided exactly where the soup is closed.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/vec3.hpp"

namespace ddmesh {

using Triangle = std::array<Vec3, 3>;

// The solid angle of the triangle (a, b, c) seen from p, over 4 pi (Van Oosterom and Strackee
// 1983: tan(omega / 2) = det[A, B, C] / (|A||B||C| + (A.B)|C| + (A.C)|B| + (B.C)|A|), A = a - p
// ...), in [-1/2, 1/2]: positive when p is behind the triangle (its normal (b - a) x (c - a)
// points away from p), so that the solid angles of a closed outward mesh sum to 1 inside. The
// sign of the determinant is exact, a p on the triangle's plane is decided as
// p + (e, e^2, e^3), e -> 0+, as ray_crossing decides it.
double triangle_winding(Vec3 a, Vec3 b, Vec3 c, Vec3 p);

// The signed crossing of the ray from p along +x with the triangle (a, b, c): +1 where the ray
// leaves through it (the x component of (b - a) x (c - a) positive), -1 where it enters, 0
// where it misses. Exact, with Simulation of Simplicity (Edelsbrunner and Muecke 1990) on the
// query: p stands for p + (e, e^2, e^3), e -> 0+, which lies on the plane of no triangle of
// non-zero area, and whose ray meets no edge or vertex; a triangle of zero area is crossed by
// no ray. The sum over a closed soup (each edge used as often in each direction) is its
// winding number around p, whatever the triangles' order.
int ray_crossing(Vec3 a, Vec3 b, Vec3 c, Vec3 p);

// Caps that close the holes of an oriented triangle soup: its net boundary is the chain of
// edges used more often in one direction than in the other; for each connected piece of it, a
// fan of triangles from the piece's vertex centroid to each of its edges (with multiplicity),
// oriented against the soup's use, so that soup and caps together use every edge as often in
// each direction (a closed chain). The generalized winding number of the soup is then the
// winding number of soup and caps, an integer counted by ray crossings, minus the caps' solid
// angle (WindingNumber).
//   points     #V positions (coincident points must share one index)
//   triangles  #T by 3 indices into points
// Returns one cap per piece, its triangles in the order of a walk along its edges.
std::vector<std::vector<Triangle>> hole_caps(const std::vector<Vec3>& points,
                                             const std::vector<std::array<uint32_t, 3>>& triangles);

// The generalized winding number w(p) = sum of the triangles' solid angles / 4 pi of an
// oriented triangle soup M, and its inside, w > 1/2.
//
// Design. Barill et al. (2018) evaluate w fast with a tree over the triangles whose far
// clusters are replaced by a truncated expansion (a dipole and higher terms); their error is
// small but not zero, so a point near the surface of a closed mesh could be decided
// differently from an exact crossing test. Here w is split exactly instead: with caps C that
// close M's holes (hole_caps), M + C is a closed chain, so
//   w_M(p) = k(p) - w_C(p),   k = the crossings of M + C by the ray from p (an integer),
// an identity of solid angles (they add up over triangles), for any caps. k is counted with
// exact predicates over a grid of the triangles' projections on the yz plane (the ray runs
// along +x: it meets only the triangles listed in the grid cell of p's (y, z) and ahead of
// p), so a closed mesh (no caps) gets exactly the inside of the exact crossing test, on its
// faces, edges and vertices too (the same symbolic perturbation). Only the caps' term is
// evaluated in floating point, with Barill's hierarchy reduced to two levels: caps are cut
// into clusters of up to 32 consecutive triangles; a cluster of area S at distance d from p
// has |w| <= S / (4 pi d^2) (each triangle's solid angle is at most its area over the square
// of its distance), so far clusters are bounded (to decide inside) or replaced by their
// dipole (to evaluate w), near ones summed triangle by triangle. A query far from every
// hole costs one grid lookup and a few bounds; its error is that of a sum of a few solid
// angles, about 1e-15, and decides wrongly only within that of the surface w = 1/2.
class WindingNumber {
 public:
  //   triangles  the oriented soup M
  //   caps       caps closing its holes (hole_caps), none for a closed soup
  WindingNumber(const std::vector<Triangle>& triangles,
                const std::vector<std::vector<Triangle>>& caps);

  // The winding number of M + C around p: exact (an integer).
  int crossings(Vec3 p) const;
  // w(p), with far cap clusters replaced by their dipole (an absolute error below 1e-4 for
  // each cluster; none where M is closed).
  double operator()(Vec3 p) const;
  // Whether w(p) > 1/2: exact where M is closed; else far clusters are only bounded, and the
  // caps' solid angle summed exactly when the bounds do not decide.
  bool inside(Vec3 p) const;
  // Whether M had no holes (no caps).
  bool closed() const { return clusters_.empty(); }

 private:
  // A triangle of M + C as the crossing test reads it: its yz box and largest x first.
  struct Entry {
    double y_min, y_max, z_min, z_max, x_max;
    Vec3 a, b, c;
  };
  // Consecutive cap triangles with their box, total area and area vector.
  struct Cluster {
    Vec3 lo, hi, centroid, area_vector;
    double area = 0;
    uint32_t begin = 0, end = 0;  // into caps_
  };
  // Bound of |w| of the cluster at p (infinite when p is in its box).
  static double bound(const Cluster& c, Vec3 p);
  double cluster_winding(const Cluster& c, Vec3 p) const;

  std::vector<Entry> entries_;
  double y0_ = 0, z0_ = 0, inverse_cell_ = 1;
  int64_t ny_ = 0, nz_ = 0;
  std::vector<uint32_t> cell_start_;  // (ny * nz + 1) offsets into cell_entries_
  std::vector<uint32_t> cell_entries_;
  std::vector<Triangle> caps_;
  std::vector<Cluster> clusters_;
};

}  // namespace ddmesh
