// ddmesh: the generalized winding number of an oriented triangle soup (Jacobson, Kavan and
// Sorkine-Hornung 2013): inside and outside of meshes with holes, self-intersections and
// overlapping parts, decided exactly where the soup is closed.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/core/vec3.hpp"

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
// evaluated in floating point, with Barill's hierarchy: a tree over the caps' triangles
// (leaves of up to 32 consecutive ones, split at the median of the longest side); a node of
// area S at distance d from p has |w| <= S / (4 pi d^2) (each triangle's solid angle is at
// most its area over the square of its distance), so far nodes are only bounded (to decide
// inside, the sum exact where the bounds do not decide) or replaced by their dipole (to
// evaluate w), near leaves summed triangle by triangle. A query far from every hole costs
// one grid lookup and a bound; where the caps' sum decides, its error is that of a sum of
// solid angles, about 1e-15, wrong only that close to the surface w = 1/2.
class WindingNumber {
 public:
  //   triangles  the oriented soup M
  //   caps       caps closing its holes (hole_caps), none for a closed soup
  WindingNumber(const std::vector<Triangle>& triangles,
                const std::vector<std::vector<Triangle>>& caps);

  // The winding number of M + C around p: exact (an integer).
  int crossings(Vec3 p) const;
  // w(p), with far nodes of the caps' tree replaced by their dipole (an absolute error below
  // 1e-4 for each such node; none where M is closed).
  double operator()(Vec3 p) const;
  // Whether w(p) > 1/2: exact where M is closed; else far nodes are only bounded, nearer ones
  // when the bounds do not decide, and then every cap triangle summed.
  bool inside(Vec3 p) const;
  // Whether M had no holes (no caps).
  bool closed() const { return nodes_.empty(); }

 private:
  // A triangle of M + C as the crossing test reads it: its yz box and largest x first.
  struct Entry {
    double y_min, y_max, z_min, z_max, x_max;
    Vec3 a, b, c;
  };
  // A node of the caps' tree: its box, total area, area vector and area-weighted centroid;
  // a leaf's cap triangles, or an inner node's children.
  struct Node {
    Vec3 lo, hi, centroid, area_vector;
    double area = 0;
    uint32_t begin = 0, end = 0;   // a leaf's triangles in caps_
    uint32_t left = 0, right = 0;  // an inner node's children (0: a leaf)
  };
  // The grid coordinate of v along an axis of n grid cells starting at v0: monotone in v.
  int64_t cell(double v, double v0, int64_t n) const;
  // Builds the tree over leaves[begin, end) into nodes_; returns its root's index.
  uint32_t build_tree(std::vector<Node>& leaves, size_t begin, size_t end);
  // Bound of |w| of the node at p (infinite when p is in its box).
  static double bound(const Node& n, Vec3 p);
  double leaf_winding(const Node& n, Vec3 p) const;
  // The caps' solid angle at p summed over the leaves of nodes whose bound is at least `far`;
  // `slack` gets the sum of the other nodes' bounds.
  double caps_winding(Vec3 p, double far, double& slack) const;

  std::vector<Entry> entries_;
  double y0_ = 0, z0_ = 0, inverse_cell_ = 1;
  int64_t ny_ = 0, nz_ = 0;
  std::vector<uint32_t> cell_start_;  // (ny * nz + 1) offsets into cell_entries_
  std::vector<uint32_t> cell_entries_;
  std::vector<Triangle> caps_;
  std::vector<Node> nodes_;  // the caps' tree, root first
};

}  // namespace ddmesh
