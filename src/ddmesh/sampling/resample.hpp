// ddmesh: keeping the sampling good while the surface moves, and the air lattice out of the
// objects' way.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/locate/locator.hpp"
#include "ddmesh/motion/motion.hpp"
#include "ddmesh/scene/air_lattice.hpp"
#include "ddmesh/scene/scene.hpp"
#include "ddmesh/surface/extraction.hpp"

namespace ddmesh {

struct ResampleStats {
  size_t inserted = 0;          // midpoints of long surface edges
  size_t merged = 0;            // surface points dropped for being too close to another
  size_t floaters_removed = 0;  // object points far from every surface
  size_t lattice_removed = 0;   // air lattice points an object came too close to
  size_t lattice_restored = 0;  // air lattice points put back where the objects left

  ResampleStats& operator+=(const ResampleStats& o) {
    inserted += o.inserted, merged += o.merged, floaters_removed += o.floaters_removed;
    lattice_removed += o.lattice_removed, lattice_restored += o.lattice_restored;
    return *this;
  }
};

// The merge's rule: of `points` in order, each one closer than r to one kept before it is
// dropped, unless kept[i] says to keep it anyway. Returns whether each one is dropped, found
// on `threads` threads (the same on any).
std::vector<uint8_t> merge_close(const std::vector<Vec3>& points, const std::vector<uint8_t>& kept,
                                 double r, int threads = 1);

// Runs after each motion, on the moved points of a frame.
//
// Surface (when settings.surface): every edge of the frame's material surfaces whose moved
// length exceeds split_above h gets its midpoint as a new point (previous position: the
// midpoint of the edge in the frame, so reverse advection stays defined; object, shared
// flag and durability from its endpoints); then surface points closer than merge_below h to
// another are dropped, the newest first; and object points on no surface (floaters, points
// left in the air) farther than floater_distance h from every surface point are dropped.
// Lattice points of either kind are never dropped by these rules.
//
// Air lattice: a lattice point closer than `clearance` to a moved object point is taken out;
// a point of frame 0's lattice that is missing comes back (with a new id) once no object
// point is that close and it lies in the air of the frame (found with `locator`, built over
// the frame's mesh). The lattice never moves. With a graded lattice, the lattice wanted is
// not frame 0's but the one `graded` wants around the moved object points: a present lattice
// point it does not want is taken out too, and a wanted one that is missing is put in on the
// same conditions.
class Resampler {
 public:
  Resampler(ResampleSettings settings, double spacing, double clearance,
            std::optional<GradedLattice> graded = std::nullopt)
      : s_(settings), h_(spacing), clearance_(clearance), graded_(std::move(graded)) {}

  // On `threads` threads (the result does not depend on them).
  ResampleStats apply(const Frame& frame, const std::vector<MaterialSurface>& surfaces,
                      const PointLocator& locator, MovedPoints& moved, int threads = 1);

  // Frame 0's air lattice, as recorded (for checkpoints), and putting it back on resume.
  const std::vector<Vec3>& lattice_home() const { return lattice_home_; }
  void restore_lattice_home(std::vector<Vec3> home) {
    lattice_home_ = std::move(home);
    recorded_ = true;
  }

 private:
  void resample_surface(const Frame& frame, const std::vector<MaterialSurface>& surfaces,
                        MovedPoints& moved, ResampleStats& stats, int threads) const;
  void maintain_lattice(const Frame& frame, const PointLocator& locator, MovedPoints& moved,
                        ResampleStats& stats, int threads);

  ResampleSettings s_;
  double h_, clearance_;
  std::optional<GradedLattice> graded_;
  std::vector<Vec3> lattice_home_;  // frame 0's air lattice, recorded on the first call
  bool recorded_ = false;
};

}  // namespace ddmesh
