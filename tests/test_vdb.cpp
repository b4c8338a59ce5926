// OpenVDB files in and out (issue 28): velocity grids as a motion, level sets of the surfaces.
// The files are written and read here with OpenVDB itself; without it (a build without
// libopenvdb-dev) the tests check that the scene and the format are refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#ifdef DDMESH_HAVE_OPENVDB
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#endif

#include "ddmesh/core/error.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/io/mesh_file.hpp"
#include "ddmesh/io/vdb.hpp"
#include "ddmesh/motion/vdb_velocity.hpp"
#include "ddmesh/scene/scene.hpp"
#include "test_support.hpp"

using namespace ddmesh;
using test_support::Result;
using test_support::run;
using test_support::temp_dir;
namespace fs = std::filesystem;

namespace {

// A sphere in the unit cube moved by `motion`, as scene JSON.
nlohmann::json sphere_in_unit_cube(const nlohmann::json& motion) {
  return test_support::sphere_in_unit_cube(0.04, motion, {0.5, 0.75, 0.5}, 4);
}

#ifdef DDMESH_HAVE_OPENVDB
// Writes a Vec3f grid named `name` to `path`: `velocity` at every voxel (of `voxel`) over
// [-0.1, 1.1]^3, or, with `voxel` 0, none and `velocity(0)` as the background everywhere.
template <typename F>
void write_velocity(const fs::path& path, const std::string& name, double voxel, F velocity) {
  openvdb::initialize();
  const Vec3 background = voxel > 0 ? Vec3{} : velocity(Vec3{});
  auto grid = openvdb::Vec3fGrid::create(
      openvdb::Vec3f(float(background.x), float(background.y), float(background.z)));
  grid->setName(name);
  if (voxel > 0) {
    grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
    auto a = grid->getAccessor();
    const int n = int(std::lround(1.2 / voxel));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        for (int k = 0; k <= n; ++k) {
          const openvdb::Coord c(i - n / 12, j - n / 12, k - n / 12);
          const Vec3 x{c.x() * voxel, c.y() * voxel, c.z() * voxel};
          const Vec3 v = velocity(x);
          a.setValue(c, openvdb::Vec3f(float(v.x), float(v.y), float(v.z)));
        }
  }
  openvdb::io::File(path.string()).write(openvdb::GridPtrVec{grid});
}
#endif

}  // namespace

#ifdef DDMESH_HAVE_OPENVDB

// Zalesak's rotation sampled into a VDB (a linear field: trilinear sampling is exact) moves
// the points as the analytic field does, to the grid's float precision, with the same RK4.
TEST(Vdb, AVelocityGridMovesPointsAsTheAnalyticFieldItSamples) {
  const fs::path d = temp_dir("vdb_rotation");
  const double period = 1, w = 2 * 3.14159265358979323846 / period;
  write_velocity(d / "rotation.vdb", "vel", 0.05, [&](Vec3 x) {
    return Vec3{w * (0.5 - x.y), w * (x.x - 0.5), 0};
  });
  const Scene analytic = parse_scene(
      sphere_in_unit_cube(
          {{"type", "velocity_field"}, {"field", "rotation"}, {"period", 1}, {"dt", 0.01}}),
      "analytic");
  const Scene sampled =
      parse_scene(sphere_in_unit_cube(
                      {{"type", "vdb_velocity"}, {"path", "rotation.vdb"}, {"frame_rate", 100}}),
                  "sampled", d.string());
  Simulation a(analytic, "analytic", {}), b(sampled, "sampled", {});
  for (int f = 0; f < 4; ++f) a.step(), b.step();
  std::map<uint64_t, Vec3> at;
  for (size_t v = 0; v < a.frame().points.size(); ++v)
    at[a.frame().points.ids[v]] = a.frame().points.positions[v];
  double worst = 0;
  size_t compared = 0;
  for (size_t v = 0; v < b.frame().points.size(); ++v)
    if (const auto it = at.find(b.frame().points.ids[v]); it != at.end())
      worst = std::max(worst, norm(it->second - b.frame().points.positions[v])), ++compared;
  EXPECT_GT(compared, 0.9 * b.frame().points.size());
  EXPECT_LT(worst, 1e-6);  // the points moved about 0.04 (0.25 turn a second, 0.04 s)
}

// A sequence, vel.####.vdb: frame k is made with the file of frame k - 1.
TEST(Vdb, ASequenceStepsItsFileEachFrame) {
  const fs::path d = temp_dir("vdb_sequence");
  write_velocity(d / "vel.0000.vdb", "vel", 0, [](Vec3) { return Vec3{1, 0, 0}; });
  write_velocity(d / "vel.0001.vdb", "vel", 0, [](Vec3) { return Vec3{0, 1, 0}; });
  EXPECT_EQ(vdb_frame_path("a/vel.####.vdb", 7), "a/vel.0007.vdb");
  EXPECT_EQ(vdb_frame_path("vel.vdb", 7), "vel.vdb");
  nlohmann::json j =
      sphere_in_unit_cube({{"type", "vdb_velocity"}, {"path", "vel.####.vdb"}, {"frame_rate", 20}});
  j["objects"][0]["transform"]["translate"] = {0.4, 0.4, 0.5};
  Simulation sim(parse_scene(j, "sequence", d.string()), "sequence", {});
  const PointSet start = sim.frame().points;
  sim.step();
  sim.step();
  std::map<uint64_t, Vec3> at;
  for (size_t v = 0; v < start.size(); ++v)
    if (start.object[v] >= 0) at[start.ids[v]] = start.positions[v];
  size_t moved = 0;
  for (size_t v = 0; v < sim.frame().points.size(); ++v)
    if (const auto it = at.find(sim.frame().points.ids[v]); it != at.end()) {
      EXPECT_LT(norm(sim.frame().points.positions[v] - it->second - Vec3{0.05, 0.05, 0}), 1e-6);
      ++moved;
    }
  EXPECT_GT(moved, 100u);
  // Frame 2 needs vel.0002.vdb, which is not there: the run stops, naming it.
  try {
    sim.step();
    ADD_FAILURE() << "a missing frame's file was not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vel.0002.vdb"), std::string::npos) << e.what();
  }
}

// Bad files exit 2, saying what is wrong, before anything is written.
TEST(Vdb, BadVelocityFilesAreRefused) {
  const fs::path d = temp_dir("vdb_bad");
  write_velocity(d / "good.vdb", "vel", 0.1, [](Vec3 x) { return x; });
  openvdb::FloatGrid::Ptr density = openvdb::FloatGrid::create(1.0f);
  density->setName("density");
  openvdb::io::File((d / "float.vdb").string()).write(openvdb::GridPtrVec{density});
  std::ofstream(d / "text.vdb") << "not a VDB file\n";
  std::ifstream in(d / "good.vdb", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(d / "truncated.vdb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  for (const auto& [file, grid, says] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"nowhere.vdb", "vel", "no such file"},
           {"text.vdb", "vel", "not a readable VDB file"},
           {"truncated.vdb", "vel", "not a readable VDB file"},
           {"good.vdb", "velocity", "no grid named 'velocity' (its grids: vel)"},
           {"float.vdb", "density", "holds float values, not velocities"}}) {
    SCOPED_TRACE(file);
    std::ofstream(d / "scene.json")
        << sphere_in_unit_cube({{"type", "vdb_velocity"}, {"path", file}, {"grid", grid}}).dump();
    const Result r = run("run " + (d / "scene.json").string() + " --out " + (d / "out").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
    EXPECT_NE(r.output.find((d / file).string()), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(d / "out"));
  }
}

// --format vdb: one FloatGrid level set a material, named after it, negative inside, whose
// zero crossing lies within 0.5 h of the PLY surface of that material.
TEST(Vdb, LevelSetsOfEachMaterialCrossZeroOnThePlySurface) {
  const fs::path d = temp_dir("vdb_level_sets");
  std::ofstream(d / "scene.json") << R"({
    "name": "two", "spacing": 0.08, "domain_margin": 0.3, "frames": 1, "seed": 3,
    "objects": [{"shape": "sphere", "radius": 0.5, "material": 1},
                {"shape": "box", "size": [0.6, 0.6, 0.6], "material": 2,
                 "transform": {"translate": [1.3, 0, 0]}}],
    "motion": {"type": "rigid", "rotate_deg_per_frame": [0, 0, 5]}})";
  const Result r = run("run " + (d / "scene.json").string() + " --quiet --format ply,vdb --out " +
                       (d / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  openvdb::initialize();
  openvdb::io::File file((d / "out" / "frames" / "frame_00001.vdb").string());
  file.open();
  const double h = 0.08;
  PolygonSoup ply;
  ASSERT_EQ(read_polygon_soup((d / "out" / "frames" / "frame_00001.ply").string(), ply), "");
  size_t checked = 0;
  for (const auto& [material, inside] : {std::pair{1, Vec3{0, 0, 0}}, {2, Vec3{1.3, 0, 0}}}) {
    SCOPED_TRACE(material);
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(
        file.readGrid("material_" + std::to_string(material)));
    ASSERT_TRUE(grid);
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_LEVEL_SET);
    EXPECT_NEAR(grid->voxelSize()[0], h / 2, 1e-9);
    const openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> at(*grid);
    const auto phi = [&](Vec3 p) { return at.wsSample(openvdb::Vec3R(p.x, p.y, p.z)); };
    EXPECT_LT(phi(inside), 0);
    EXPECT_GT(phi(inside + Vec3{0, 3, 0}), 0);
    // The PLY's vertices of this material: those nearer its object's center.
    for (const Vec3& p : ply.points)
      if ((norm(p) < norm(p - Vec3{1.3, 0, 0})) == (material == 1)) {
        EXPECT_LT(std::fabs(phi(p)), 0.5 * h) << p.x << " " << p.y << " " << p.z;
        ++checked;
      }
  }
  EXPECT_GT(checked, 500u);
}

#else

TEST(Vdb, WithoutOpenVdbVdbFilesAreRefusedSayingHowToGetIt) {
  EXPECT_FALSE(have_openvdb());
  const fs::path d = temp_dir("vdb_absent");
  std::ofstream(d / "scene.json")
      << sphere_in_unit_cube({{"type", "vdb_velocity"}, {"path", "vel.vdb"}}).dump();
  const Result r = run("run " + (d / "scene.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("apt-get install libopenvdb-dev"), std::string::npos) << r.output;
}

#endif
