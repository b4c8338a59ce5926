// ddmesh: the grid coordinate of a point along one axis of a uniform grid.
#pragma once

#include <cstdint>

namespace ddmesh {

// Equations (3) and (4) of the thesis: floor((p - min) / S * M), here (p - min) * scale with
// scale = M / S, clamped to [0, M - 1]; NaN goes to 0. Monotone in p under rounding, so a
// point inside a tetrahedron falls between the grid coordinates of its bounding box. (The
// cast truncates, which is floor for the non-negative values that reach it; comparisons
// keep it free of libm calls, which -frounding-math does not inline.)
inline int64_t grid_coordinate(double p, double lo, double scale, int64_t cells) {
  const double t = (p - lo) * scale;
  if (!(t > 0)) return 0;
  if (t >= double(cells)) return cells - 1;
  return int64_t(t);
}

}  // namespace ddmesh
