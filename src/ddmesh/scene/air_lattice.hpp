// ddmesh: the graded air lattice: fine next to the objects' points, coarser away from them.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/scene/scene.hpp"

namespace ddmesh {

// The lattice of air points over scene.domain_box(), graded (issue 27). Its finest level is
// the uniform lattice's grid (about lattice_spacing h apart, n[a] steps along axis a); level L
// keeps the grid points whose indices are multiples of 2^L, together with those on the
// domain's faces (index 0 or n[a] on some axis) along the other axes. A point of level L is
// wanted when it lies within kAirBand level-L steps (Chebyshev, in index space) of the
// level-L grid cell of an object point; the coarsest level is wanted everywhere. So the spacing
// roughly doubles every kAirBand spacings away from the surface, and levels next to each other
// meet where the finer one's band ends (a 2:1 grading). On the domain's faces only the
// coarsest level is wanted: the hull, a box with the 8 corners, and its points stay as they
// are while the surfaces move, so that the local update need not fall back to a rebuild. Which
// points are wanted is a function of the object points alone: deterministic, the same on any thread
// count, and on resume.
//
// A point is named by its key: its finest-level indices (i, j, k), 21 bits each. Its position
// is the grid point moved by a 1e-3 spacing jitter seeded from the key and the scene's seed
// (cospherical points are a degenerate input for Delaunay), but for points on the domain's
// faces, which stay on them so that the faces are flat.
class GradedLattice {
 public:
  // Level-L steps around an object point's cell within which level L is wanted.
  static constexpr int kAirBand = 2;

  explicit GradedLattice(const Scene& scene);

  Vec3 position(uint64_t key) const;
  // Keys of the points wanted around `object_points`, sorted ascending, each once.
  std::vector<uint64_t> wanted(const std::vector<Vec3>& object_points) const;

  int levels() const { return levels_; }

 private:
  static uint64_t pack(int64_t i, int64_t j, int64_t k) {
    return uint64_t(i) | uint64_t(j) << 21 | uint64_t(k) << 42;
  }
  // The sorted level-`level` cells (keys offset by 64 an axis) of the object points near the
  // domain at level 0 (`level0`, their sorted level-0 cells) and of those farther (`far`).
  std::vector<uint64_t> object_cells(int level, const std::vector<uint64_t>& level0,
                                     const std::vector<Vec3>& far) const;
  // The coarsest level's indices along axis a: the multiples of its step, and n[a].
  std::vector<int64_t> coarsest_axis(int a) const;

  Vec3 lo_, hi_;
  double jitter_;               // 1e-3 lattice spacings
  std::array<double, 3> step_;  // the finest level's spacing along each axis
  std::array<int64_t, 3> n_;    // finest steps along each axis
  int levels_;                  // levels 0 .. levels_ - 1; levels_ - 1 is wanted everywhere
  uint64_t seed_;
};

// An estimate of the graded lattice's points for a scene (for target_cells and the memory
// check): a band of the finest spacing around the objects' area, and the coarser levels'
// bands, which add a third, and the coarsest level over the domain.
double graded_lattice_points(const Scene& scene, double spacing);

}  // namespace ddmesh
