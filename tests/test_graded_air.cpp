// The graded air lattice (scene/air_lattice.hpp): which points it wants, frame 0 with it, and
// the lattice a run keeps up with it, against oracles written from its definition.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "ddmesh/core/random.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/sampling/sampling.hpp"
#include "ddmesh/scene/air_lattice.hpp"
#include "ddmesh/surface/extraction.hpp"
#include "ddmesh/surface/statistics.hpp"
#include "test_support.hpp"

using namespace ddmesh;
using json = nlohmann::json;

namespace {

// A sphere of radius 0.15 at `center` in the unit cube at spacing h, its air uniform or graded.
Scene sphere_scene(double h, const std::string& air, json motion = {{"type", "jitter"}},
                   Vec3 center = {0.35, 0.35, 0.35}) {
  json scene = test_support::sphere_in_unit_cube(h, motion, {center.x, center.y, center.z});
  scene["air"] = air;
  return parse_scene(scene, "test scene");
}

std::vector<Vec3> positions_of(const GradedLattice& g, const std::vector<uint64_t>& keys) {
  std::vector<Vec3> out;
  for (uint64_t k : keys) out.push_back(g.position(k));
  return out;
}

// The lattice points of a frame, sorted.
std::vector<Vec3> lattice_of(const PointSet& p) {
  std::vector<Vec3> out;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.flags[i] & kLatticePoint) out.push_back(p.positions[i]);
  std::sort(out.begin(), out.end(),
            [](Vec3 a, Vec3 b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); });
  return out;
}

}  // namespace

// The definition, point by point over the finest grid: a grid point is wanted when, on some
// level it belongs to, it is within kAirBand steps of an object point's cell of that level,
// or that level is the coarsest (the only one on the domain's faces). In the unit cube at h 0.01:
// 34 finest steps a side, levels 0-3, the coarsest 8 steps apart.
TEST(GradedAir, TheWantedPointsAreThoseOfTheDefinition) {
  const Scene scene = sphere_scene(0.01, "graded");
  const GradedLattice g(scene);
  ASSERT_EQ(g.levels(), 4);
  const int64_t n = 34, band = GradedLattice::kAirBand;
  Rng rng(7);
  std::vector<Vec3> objects;
  for (int i = 0; i < 12; ++i)  // a few inside the domain, one just outside it
    objects.push_back({rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)});
  objects.push_back({1.02, 0.5, 0.5});
  // and two 5 steps outside: beyond level 0's band, within level 1's
  objects.push_back({1.16, 0.3, 0.6});
  objects.push_back({0.4, -0.12, 0.5});
  const std::vector<uint64_t> keys = g.wanted(objects);
  ASSERT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  std::vector<Vec3> wanted = positions_of(g, keys);
  const double s = 1.0 / double(n);
  size_t expected = 0;
  for (int64_t k = 0; k <= n; ++k)
    for (int64_t j = 0; j <= n; ++j)
      for (int64_t i = 0; i <= n; ++i) {
        const int64_t idx[3] = {i, j, k};
        bool want = false;
        for (int level = 0; level < g.levels() && !want; ++level) {
          const int64_t m = int64_t(1) << level;
          bool on_level = true;
          for (int64_t c : idx) on_level = on_level && (c % m == 0 || c == n);
          if (!on_level) break;
          if (level == g.levels() - 1) want = true;
          const bool face = std::any_of(idx, idx + 3, [&](int64_t c) { return c == 0 || c == n; });
          if (face) continue;  // only the coarsest level on the domain's faces
          for (const Vec3& o : objects) {
            bool near = true;
            for (int a = 0; a < 3; ++a) {
              const double cell = std::floor(o[a] / s / double(m));
              const double x = double(idx[a]) / double(m);
              near = near && x >= cell - band && x <= cell + 1 + band;
            }
            want = want || near;
          }
        }
        if (!want) continue;
        ++expected;
        const Vec3 grid{double(i) / n, double(j) / n, double(k) / n};
        const bool found = std::any_of(wanted.begin(), wanted.end(), [&](Vec3 w) {
          return norm(w - grid) < 1e-3 * 0.03 * 1.8;  // within its jitter
        });
        EXPECT_TRUE(found) << i << " " << j << " " << k;
      }
  EXPECT_EQ(keys.size(), expected);
  // With no object points only the coarsest level: 0, 8, 16, 24, 32 and 34 on each axis, the
  // domain's corners exactly.
  const std::vector<Vec3> coarse = positions_of(g, g.wanted({}));
  EXPECT_EQ(coarse.size(), 216u);
  for (double x : {0.0, 1.0})
    for (double y : {0.0, 1.0})
      for (double z : {0.0, 1.0})
        EXPECT_EQ(std::count(coarse.begin(), coarse.end(), Vec3{x, y, z}), 1);
}

// Frame 0 of Enright's sphere at h 0.02: graded air has under half the uniform lattice's
// cells (a third at h 0.01, docs/performance.md), the same closed one-piece sphere of the same
// volume, and no lattice point inside it or closer than the clearance.
TEST(GradedAir, FrameZeroHasAFractionOfTheCellsAndTheSameSphere) {
  const Scene uniform = sphere_scene(0.02, "uniform"), graded = sphere_scene(0.02, "graded");
  const Simulation a(uniform, "test", SimulationSettings{}),
      b(graded, "test", SimulationSettings{});
  EXPECT_LT(2 * b.frame().mesh.size(), a.frame().mesh.size());
  const double sphere = 4.0 / 3.0 * M_PI * std::pow(0.15, 3);
  std::vector<double> volumes;
  for (const Simulation* sim : {&a, &b}) {
    const MaterialStats st =
        material_stats(sim->frame().points.positions, sim->frame().mesh, sim->surfaces()).at(1);
    EXPECT_TRUE(st.closed);
    EXPECT_EQ(st.components, 1);
    EXPECT_NEAR(st.volume / sphere, 1.0, 0.02);  // a sampled sphere's chords cut 1.4% at h 0.02
    volumes.push_back(st.volume);
  }
  EXPECT_NEAR(volumes[1] / volumes[0], 1.0, 1e-4);
  for (const Vec3& p : lattice_of(b.frame().points))
    EXPECT_GT(norm(p - Vec3{0.35, 0.35, 0.35}), 0.15 + lattice_clearance(graded) - 1e-9);
}

// A sphere translated 2 h a frame for 8 frames: after each frame every lattice point is one
// the graded lattice wants around the object points, and every wanted point well outside the
// moved sphere (clearance + h beyond its exact surface) is there.
TEST(GradedAir, TheLatticeFollowsTheSurfaceAsItMoves) {
  const double h = 0.02;
  const Scene scene = sphere_scene(
      h, "graded", {{"type", "rigid"}, {"translate_per_frame", {2 * h, 0, 0}}}, {0.3, 0.5, 0.5});
  const GradedLattice g(scene);
  Simulation sim(scene, "test", SimulationSettings{});
  for (int f = 1; f <= 8; ++f) {
    sim.step();
    const PointSet& p = sim.frame().points;
    std::vector<Vec3> objects;
    for (size_t i = 0; i < p.size(); ++i)
      if (!(p.flags[i] & kLatticePoint)) objects.push_back(p.positions[i]);
    const std::vector<Vec3> wanted = [&] {
      std::vector<Vec3> w = positions_of(g, g.wanted(objects));
      std::sort(w.begin(), w.end(),
                [](Vec3 a, Vec3 b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); });
      return w;
    }();
    const std::vector<Vec3> lattice = lattice_of(p);
    EXPECT_TRUE(std::includes(
        wanted.begin(), wanted.end(), lattice.begin(), lattice.end(),
        [](Vec3 a, Vec3 b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); }))
        << "frame " << f;
    const Vec3 center{0.3 + 2 * h * f, 0.5, 0.5};
    size_t missing = 0;
    for (const Vec3& w : wanted)
      if (norm(w - center) > 0.15 + lattice_clearance(scene) + h &&
          !std::binary_search(lattice.begin(), lattice.end(), w, [](Vec3 a, Vec3 b) {
            return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
          }))
        ++missing;
    EXPECT_EQ(missing, 0u) << "frame " << f;
    const MaterialStats st = material_stats(p.positions, sim.frame().mesh, sim.surfaces()).at(1);
    EXPECT_TRUE(st.closed);
    EXPECT_EQ(st.components, 1);
  }
}

// Graded air changes no guarantee: the frames are the same on 1 and 2 threads, with the local
// update and with a full rebuild, and after a resume from a checkpoint.
TEST(GradedAir, FramesAreTheSameOnTwoThreadsRebuiltAndResumed) {
  const Scene scene = sphere_scene(
      0.02, "graded", {{"type", "velocity_field"}, {"field", "enright"}, {"dt", 0.01}});
  auto run = [&](int threads, const std::string& remesh, int frames) {
    SimulationSettings s;
    s.threads = threads;
    s.remesh = remesh;
    Simulation sim(scene, "test", s);
    for (int f = 0; f < frames; ++f) sim.step();
    return sim;
  };
  const Simulation one = run(1, "local", 6);
  for (const Simulation& other : {run(2, "local", 6), run(1, "rebuild", 6)}) {
    EXPECT_EQ(other.frame().points.positions, one.frame().points.positions);
    EXPECT_EQ(other.frame().points.ids, one.frame().points.ids);
    EXPECT_EQ(other.frame().mesh.cells, one.frame().mesh.cells);
    EXPECT_EQ(other.frame().mesh.labels, one.frame().mesh.labels);
  }
  const Simulation half = run(1, "local", 3);
  Simulation resumed =
      Simulation::resume(scene, "test", SimulationSettings{}, half.checkpoint(0, {}), "checkpoint");
  for (int f = 0; f < 3; ++f) resumed.step();
  EXPECT_EQ(resumed.frame().points.positions, one.frame().points.positions);
  EXPECT_EQ(resumed.frame().points.ids, one.frame().points.ids);
  EXPECT_EQ(resumed.frame().mesh.labels, one.frame().mesh.labels);
}
