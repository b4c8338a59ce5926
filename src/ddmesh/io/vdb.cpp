#include "ddmesh/io/vdb.hpp"

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <filesystem>
#include <sstream>

#include "ddmesh/core/error.hpp"

namespace ddmesh {

namespace {

void initialize() {
  static const bool once = (openvdb::initialize(), true);
  (void)once;
}

// A grid of vectors (Vec3f or Vec3d), sampled with `Sampler`.
template <typename Grid>
class Sampled final : public VelocityGrid {
 public:
  explicit Sampled(typename Grid::ConstPtr grid) : grid_(std::move(grid)) {}
  std::vector<Vec3> sample(const std::vector<Vec3>& points) const override {
    return grid_->getGridClass() == openvdb::GRID_STAGGERED
               ? sample_with<openvdb::tools::StaggeredBoxSampler>(points)
               : sample_with<openvdb::tools::BoxSampler>(points);
  }

 private:
  template <typename Sampler>
  std::vector<Vec3> sample_with(const std::vector<Vec3>& points) const {
    // The sampler keeps a reference to the accessor: it must outlive the sampler.
    const typename Grid::ConstAccessor accessor = grid_->getConstAccessor();
    const openvdb::tools::GridSampler<typename Grid::ConstAccessor, Sampler> sampler(
        accessor, grid_->transform());
    std::vector<Vec3> out(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const auto v = sampler.wsSample(openvdb::Vec3R(points[i].x, points[i].y, points[i].z));
      out[i] = {double(v[0]), double(v[1]), double(v[2])};
    }
    return out;
  }
  typename Grid::ConstPtr grid_;
};

}  // namespace

bool have_openvdb() { return true; }

std::unique_ptr<VelocityGrid> VelocityGrid::read(const std::string& path, const std::string& name) {
  initialize();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  openvdb::GridBase::Ptr base;
  try {
    openvdb::io::File file(path);
    // No delayed loading: with it, a truncated file's grid hung in its first read (the
    // memory-mapped pages past the end); read at once, it throws.
    file.open(false);
    if (!file.hasGrid(name)) {
      std::string names;
      for (auto it = file.beginName(); it != file.endName(); ++it)
        names += (names.empty() ? "" : ", ") + it.gridName();
      throw InputError(path + ": no grid named '" + name +
                       "' (its grids: " + (names.empty() ? "none" : names) + ")");
    }
    base = file.readGrid(name);
  } catch (const openvdb::Exception& e) {
    throw InputError(path + ": not a readable VDB file (" + e.what() + ")");
  } catch (const std::ios_base::failure& e) {
    throw InputError(path + ": not a readable VDB file (" + e.what() + ")");
  }
  if (auto f = openvdb::gridConstPtrCast<openvdb::Vec3fGrid>(base))
    return std::make_unique<Sampled<openvdb::Vec3fGrid>>(f);
  if (auto d = openvdb::gridConstPtrCast<openvdb::Vec3dGrid>(base))
    return std::make_unique<Sampled<openvdb::Vec3dGrid>>(d);
  throw InputError(path + ": grid '" + name + "' holds " + base->valueType() +
                   " values, not velocities (vec3s or vec3d)");
}

std::string encode_vdb_level_sets(const std::vector<LevelSetMesh>& meshes, double voxel,
                                  double half_width) {
  initialize();
  const openvdb::math::Transform::Ptr transform =
      openvdb::math::Transform::createLinearTransform(voxel);
  openvdb::GridPtrVec grids;
  for (const LevelSetMesh& m : meshes) {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    for (const Vec3& p : m.vertices) points.emplace_back(float(p.x), float(p.y), float(p.z));
    for (const auto& f : m.faces) triangles.emplace_back(f[0], f[1], f[2]);
    openvdb::FloatGrid::Ptr grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(
        *transform, points, triangles, float(half_width));
    grid->setName(m.name);
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    grids.push_back(grid);
  }
  std::ostringstream out(std::ios_base::binary);
  openvdb::io::Stream(out).write(grids);
  return out.str();
}

}  // namespace ddmesh
