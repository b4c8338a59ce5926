// ddmesh: OpenVDB files: velocity grids in (the vdb_velocity motion) and narrow-band level
// sets out (`--format vdb`). Built with Debian's libopenvdb-dev when CMake finds it (vdb.cpp);
// without it (vdb_absent.cpp) have_openvdb() is false and the rest throws InputError saying
// how to get it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ddmesh/core/vec3.hpp"

namespace ddmesh {

bool have_openvdb();

// A Vec3f or Vec3d grid of a .vdb file, sampled trilinearly in world space (OpenVDB's
// BoxSampler; its StaggeredBoxSampler for a grid of class "staggered"); zero outside its
// active voxels' background.
class VelocityGrid {
 public:
  virtual ~VelocityGrid() = default;
  // The grid named `grid` of the file at `path`. Throws InputError naming the file: no such file,
  // not a VDB file, damaged or truncated, no grid of that name (the names it has), or values
  // that are not vectors of 3.
  static std::unique_ptr<VelocityGrid> read(const std::string& path, const std::string& grid);
  // The velocity at each point.
  virtual std::vector<Vec3> sample(const std::vector<Vec3>& points) const = 0;
};

// A closed triangle mesh to make a level set of, and the grid's name.
struct LevelSetMesh {
  std::string name;
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> faces;
};

// The meshes as narrow-band level sets (OpenVDB's meshToLevelSet: signed distance, negative
// inside, `half_width` voxels each side), FloatGrids of class level set named after their
// mesh, with voxels of `voxel` scene units, in the bytes of one .vdb file.
std::string encode_vdb_level_sets(const std::vector<LevelSetMesh>& meshes, double voxel,
                                  double half_width);

}  // namespace ddmesh
