#include "openvdb_advection.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetAdvect.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ddmesh {

namespace {

// ddmesh's field (field_velocity) in OpenVDB's velocity-field interface.
struct DdmeshField {
  using ValueType = float;
  using VectorType = openvdb::math::Vec3<float>;
  VelocityFieldParams params;
  openvdb::math::Transform transform() const { return openvdb::math::Transform(); }
  VectorType operator()(const openvdb::Vec3d& x, ValueType t) const {
    const Vec3 u = field_velocity(params, {x[0], x[1], x[2]}, t);
    return VectorType(float(u.x), float(u.y), float(u.z));
  }
  VectorType operator()(const openvdb::Coord& ijk, ValueType t) const {
    return (*this)(ijk.asVec3d(), t);
  }
};

// The solid's signed distance at the voxels within `half_width` voxels of its surface, the
// inside's sign flood-filled.
openvdb::FloatGrid::Ptr level_set(const Solid& shape, double h, double half_width) {
  const float background = float(half_width * h);
  auto grid = openvdb::FloatGrid::create(background);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto acc = grid->getAccessor();
  const auto [lo, hi] = shape.bounding_box();
  const int pad = int(std::ceil(half_width)) + 1;
  const openvdb::Coord a(int(std::floor(lo.x / h)) - pad, int(std::floor(lo.y / h)) - pad,
                         int(std::floor(lo.z / h)) - pad),
      b(int(std::ceil(hi.x / h)) + pad, int(std::ceil(hi.y / h)) + pad,
        int(std::ceil(hi.z / h)) + pad);
  for (int i = a.x(); i <= b.x(); ++i)
    for (int j = a.y(); j <= b.y(); ++j)
      for (int k = a.z(); k <= b.z(); ++k) {
        const double d = shape.signed_distance({i * h, j * h, k * h});
        if (std::fabs(d) < background) acc.setValue(openvdb::Coord(i, j, k), float(d));
      }
  openvdb::tools::signedFloodFill(grid->tree());
  return grid;
}

TriangleSurface mesh_of(const openvdb::FloatGrid& grid) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, triangles, quads, 0.0);
  TriangleSurface s;
  for (const auto& p : points) s.vertices.push_back({p[0], p[1], p[2]});
  for (const auto& t : triangles) s.faces.push_back({t[0], t[1], t[2]});
  for (const auto& q : quads) {
    s.faces.push_back({q[0], q[1], q[2]});
    s.faces.push_back({q[0], q[2], q[3]});
  }
  return s;
}

template <typename Field>
void advect(openvdb::FloatGrid& grid, const Field& field, const VelocityFieldParams& p, int frames,
            const std::vector<int>& keep, LevelSetRun& run) {
  openvdb::tools::LevelSetAdvection<openvdb::FloatGrid, Field> advection(grid, field);
  advection.setSpatialScheme(openvdb::math::HJWENO5_BIAS);
  advection.setTemporalScheme(openvdb::math::TVD_RK2);
  for (int k = 1; k <= frames; ++k) {
    advection.advect((k - 1) * p.dt, k * p.dt);
    if (std::find(keep.begin(), keep.end(), k) != keep.end()) run.surfaces.push_back(mesh_of(grid));
  }
}

}  // namespace

std::optional<LevelSetRun> openvdb_advection(const Solid& shape, double h,
                                             const VelocityFieldParams& field, int frames,
                                             const std::vector<int>& keep, int threads) {
  openvdb::initialize();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  const auto start = std::chrono::steady_clock::now();
  LevelSetRun run;
  auto grid = level_set(shape, h, 3.0);
  if (std::find(keep.begin(), keep.end(), 0) != keep.end()) run.surfaces.push_back(mesh_of(*grid));
  if (field.field == Field::kEnright && field.period == 3)
    advect(*grid, openvdb::tools::EnrightField<float>(), field, frames, keep, run);
  else
    advect(*grid, DdmeshField{field}, field, frames, keep, run);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace ddmesh
