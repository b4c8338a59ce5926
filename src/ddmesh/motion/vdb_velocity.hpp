// ddmesh: motion along velocity grids read from OpenVDB files, as Houdini and Blender hand a
// simulation's velocities to other solvers (Houdini's VDB Advect, OpenVDB's VelocitySampler).
#pragma once

#include <memory>
#include <string>

#include "ddmesh/io/vdb.hpp"
#include "ddmesh/motion/motion.hpp"
#include "ddmesh/scene/scene.hpp"

namespace ddmesh {

struct VdbVelocityParams {
  std::string path;  // one file, or a sequence: its run of '#' is the frame, zero-padded
  std::string grid = "vel";
  double frame_rate;  // frames a second: the grids' velocities are scene units a second
  int substeps = 2;   // RK4 steps a frame
};

// The file of frame `frame` (the frame the motion starts from): the path with its run of '#'
// replaced by the frame number, zero-padded to the run's length; the path itself without one.
std::string vdb_frame_path(const std::string& path, int frame);

// Frame k's points from frame k-1's: every object point (the interior lattice's too) follows
// the grid of frame k - 1's file (the same file for all frames without '#') over 1 /
// frame_rate seconds, by RK4 in the grid, steady over the frame; air lattice points stay.
class VdbVelocityMotion final : public Motion {
 public:
  explicit VdbVelocityMotion(VdbVelocityParams params);
  MovedPoints advance(const MotionInput& input) override;

 private:
  const VelocityGrid& grid_of(int frame);
  VdbVelocityParams p_;
  std::unique_ptr<VelocityGrid> grid_;
  int grid_frame_ = -1;  // the frame whose file grid_ is
};

// The "vdb_velocity" motion from the scene's motion JSON:
//   {"type": "vdb_velocity", "path": "vel.####.vdb" or a file (relative to the scene's
//    folder), "grid": its name (default "vel"), "frame_rate": frames a second (default the
//    scene's), "substeps": RK4 steps a frame (default 2)}
// Frame 0's file is read at once: a bad one is refused before the run starts.
std::unique_ptr<Motion> make_vdb_velocity_motion(const Scene& scene, const JsonReader& r);

}  // namespace ddmesh
