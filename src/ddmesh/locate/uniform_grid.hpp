// ddmesh: the uniform grid over a mesh's bounding box that the grid locators share.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/core/vec3.hpp"

namespace ddmesh {

// A box cut into res[0] x res[1] x res[2] grid cells, linearized in row-major order
// (x fastest), as the thesis' array C (chapter 3.1.1).
struct UniformGrid {
  Vec3 lo, hi;     // the bounding box
  Vec3 scale;      // M_i / S_i per axis
  Vec3 cell_size;  // S_i / M_i per axis
  std::array<int64_t, 3> res{1, 1, 1};

  // The grid over the points' bounding box with about `cells` grid cells, close to cubes:
  // equation (2), M_i = S_i cbrt(M / V). (The thesis prints a square root; in 3D the cube
  // root gives M grid cells.) Each M_i is at most 2^20, so their product cannot overflow.
  static UniformGrid around(const std::vector<Vec3>& points, double cells);

  uint64_t cell_count() const { return uint64_t(res[0]) * uint64_t(res[1]) * uint64_t(res[2]); }

  // Equations (3) and (4): floor((p - min) / S * M) along one axis, clamped to [0, M - 1],
  // NaN to 0. Monotone in p under rounding, so a point inside a tetrahedron falls between
  // the grid coordinates of the tetrahedron's bounding box. (The cast truncates, which is
  // floor for the non-negative values that reach it; comparisons keep it free of libm
  // calls, which -frounding-math does not inline.)
  int64_t coordinate(double p, int axis) const {
    const double t = (p - lo[axis]) * scale[axis];
    if (!(t > 0)) return 0;
    if (t >= double(res[axis])) return res[axis] - 1;
    return int64_t(t);
  }
  uint64_t index(int64_t x, int64_t y, int64_t z) const {
    return uint64_t((z * res[1] + y) * res[0] + x);
  }
  uint64_t index(Vec3 p) const {
    return index(coordinate(p.x, 0), coordinate(p.y, 1), coordinate(p.z, 2));
  }
  bool contains(Vec3 p) const {  // false for NaN
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
  Vec3 center(int64_t x, int64_t y, int64_t z) const {
    return lo + Vec3{(double(x) + 0.5) * cell_size.x, (double(y) + 0.5) * cell_size.y,
                     (double(z) + 0.5) * cell_size.z};
  }
};

inline UniformGrid UniformGrid::around(const std::vector<Vec3>& points, double cells) {
  UniformGrid g;
  g.lo = g.hi = points.empty() ? Vec3{} : points[0];
  for (const Vec3& p : points) {
    g.lo = min(g.lo, p);
    g.hi = max(g.hi, p);
  }
  const Vec3 S = g.hi - g.lo;
  const double V = S.x * S.y * S.z;
  const double k = V > 0 ? std::cbrt((cells > 1 ? cells : 1) / V) : 0.0;
  for (int i = 0; i < 3; ++i) {
    const double m = S[i] * k + 0.5;  // rounded to the nearest count, at least 1
    g.res[i] = m < 1 ? 1 : (m > double(1 << 20) ? int64_t(1) << 20 : int64_t(m));
    g.scale[i] = S[i] > 0 ? double(g.res[i]) / S[i] : 0.0;
    g.cell_size[i] = S[i] / double(g.res[i]);
  }
  return g;
}

}  // namespace ddmesh
