// ddmesh: OpenVDB's level-set advection of a scene's shape along a velocity field, the
// Eulerian method ddmesh is compared with in `ddmesh bench enright` and `bench zalesak`.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "ddmesh/io/vdb.hpp"  // have_openvdb()
#include "ddmesh/motion/velocity_field.hpp"
#include "ddmesh/shapes/solid.hpp"

namespace ddmesh {

// A triangle surface (OpenVDB's quads split in two).
struct TriangleSurface {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> faces;
};

struct LevelSetRun {
  double seconds = 0;  // from the level set's making to the last frame's advection
  std::vector<TriangleSurface> surfaces;  // at each frame asked for
};

// `shape` as a narrow-band level set (voxel size h, half width 3 voxels), advected with
// tools::LevelSetAdvection (HJWENO5 in space, TVD-RK2 in time) frame by frame, from t = 0 to
// frames * field.dt, on `threads` TBB threads: OpenVDB's own EnrightField for the enright
// field of period 3, the same formula as ddmesh's (field_velocity) for the others. The
// surface (tools::volumeToMesh) is kept at each frame of `keep`. None without OpenVDB.
std::optional<LevelSetRun> openvdb_advection(const Solid& shape, double h,
                                             const VelocityFieldParams& field, int frames,
                                             const std::vector<int>& keep, int threads);

}  // namespace ddmesh
