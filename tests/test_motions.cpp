// Motions of the thesis' chapter 4: weathering, colliding objects, resampling, and the
// surface repair and curvature they rely on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <tuple>

#include "ddmesh/core/chunked.hpp"
#include "ddmesh/core/error.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/core/random.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/remesh/delaunay.hpp"
#include "ddmesh/sampling/resample.hpp"
#include "ddmesh/sampling/sampling.hpp"
#include "ddmesh/surface/curvature.hpp"
#include "ddmesh/surface/extraction.hpp"
#include "ddmesh/surface/repair.hpp"
#include "ddmesh/surface/statistics.hpp"

using namespace ddmesh;
using json = nlohmann::json;

namespace {

Scene scene_of(json objects, double spacing, json motion, double margin = 0.3) {
  return parse_scene({{"name", "test"},
                      {"spacing", spacing},
                      {"domain_margin", margin},
                      {"objects", objects},
                      {"motion", motion}},
                     "test scene");
}

// The scene's simulation as `ddmesh run` steps it, relabeling with `walk`.
Simulation simulation_of(const Scene& s) {
  SimulationSettings settings;
  settings.threads = 2;
  settings.locator = "walk";
  return Simulation(s, "test scene", settings);
}

// Frame 0's metrics and those of `frames` steps.
std::vector<FrameMetrics> run_frames(Simulation& sim, int frames) {
  std::vector<FrameMetrics> out{sim.measure()};
  for (int k = 0; k < frames; ++k) out.push_back(sim.step());
  return out;
}

// pi^(1/3) (6V)^(2/3) / A: 1 for a sphere, 0.806 for a cube.
double sphericity(const MaterialStats& s) {
  return std::cbrt(std::numbers::pi) * std::pow(6 * s.volume, 2.0 / 3.0) / s.area;
}

// Surface points per h^2 of surface area.
double density(const MaterialStats& s, double h) { return double(s.vertices) * h * h / s.area; }

const json kCube = json::array({{{"shape", "box"}, {"size", {1, 1, 1}}, {"material", 1}}});

// A unit cube weathering in normalize mode at rate 0.3, spacing h.
Scene normalize_cube(double h) {
  return scene_of(kCube, h, {{"type", "weathering"}, {"mode", "normalize"}, {"rate", 0.3}});
}

void expect_all_closed(const std::vector<FrameMetrics>& frames) {
  for (const FrameMetrics& m : frames)
    for (const auto& [material, s] : m.materials)
      EXPECT_TRUE(s.closed) << "material " << material << " frame " << m.frame << " near ("
                            << s.defect.x << ", " << s.defect.y << ", " << s.defect.z << ")";
}

}  // namespace

TEST(Curvature, MeanCurvatureOfASphereIsOneOverItsRadius) {
  const double r = 0.6;
  const Scene s = scene_of(json::array({{{"shape", "sphere"}, {"radius", r}, {"material", 1}}}),
                           0.05, {{"type", "jitter"}});
  const Frame f = initial_frame(s, 2);
  const auto surfaces = material_surfaces(f.mesh);
  ASSERT_EQ(surfaces.size(), 1u);
  const VertexCurvature k = vertex_curvature(f.points.positions, surfaces[0]);
  std::vector<double> mean = k.mean;
  std::nth_element(mean.begin(), mean.begin() + mean.size() / 2, mean.end());
  EXPECT_NEAR(mean[mean.size() / 2], 1 / r, 0.05 / r);
  size_t outward = 0;
  for (size_t v = 0; v < surfaces[0].vertices.size(); ++v)
    outward += dot(k.normal[v], f.points.positions[surfaces[0].vertices[v]]) > 0;
  EXPECT_EQ(outward, surfaces[0].vertices.size());
  for (int threads : {2, 3}) {  // each thread adds to its own vertices: the same bits
    const VertexCurvature on = vertex_curvature(f.points.positions, surfaces[0], threads);
    EXPECT_EQ(on.normal, k.normal) << threads << " threads";
    EXPECT_EQ(on.mean, k.mean) << threads << " threads";
    EXPECT_EQ(on.area, k.area) << threads << " threads";
  }
}

namespace {

// The Delaunay mesh of 400 random points in the unit cube, all air.
TetMesh random_air_mesh(uint64_t seed, std::vector<Vec3>& points) {
  Rng rng(seed);
  for (int i = 0; i < 400; ++i) points.push_back({rng.uniform(), rng.uniform(), rng.uniform()});
  TetMesh mesh = delaunay_tetrahedralize(points).mesh;
  mesh.labels.assign(mesh.size(), kAir);
  return mesh;
}

// Random points labeled in three ways over several chunks of cells (kOrderedChunk): two balls of
// materials 1 and 2 that touch, a slab of 1 on the hull, and one cell in ten given a random
// label, so that the surfaces have non-manifold edges, pinches, shards and thin air.
TetMesh three_label_mesh(std::vector<Vec3>& points) {
  Rng rng(11);
  points.clear();
  for (int i = 0; i < 12000; ++i) points.push_back({rng.uniform(), rng.uniform(), rng.uniform()});
  TetMesh mesh = delaunay_tetrahedralize(points).mesh;
  mesh.labels.assign(mesh.size(), kAir);
  for (size_t c = 0; c < mesh.size(); ++c) {
    const auto& v = mesh.cells[c];
    const Vec3 m = 0.25 * (points[v[0]] + points[v[1]] + points[v[2]] + points[v[3]]);
    if (norm(m - Vec3{0.35, 0.5, 0.5}) < 0.2) mesh.labels[c] = 1;
    if (norm(m - Vec3{0.7, 0.5, 0.5}) < 0.16) mesh.labels[c] = 2;
    if (m.z < 0.08) mesh.labels[c] = 1;
    if (rng.next() % 10 == 0) mesh.labels[c] = Label(rng.next() % 3);
  }
  return mesh;
}

}  // namespace

// The thesis' vertex classes (chapter 3.1) by their definition, vertex by vertex: the labels of
// its cells, and air where it is on the hull.
TEST(VertexClasses, AreThoseOfTheirDefinitionOnAMeshOfThreeLabels) {
  std::vector<Vec3> points;
  const TetMesh mesh = three_label_mesh(points);
  ASSERT_GT(mesh.size(), 2 * size_t(kOrderedChunk));
  std::vector<std::set<Label>> labels(points.size());
  for (size_t c = 0; c < mesh.size(); ++c)
    for (int i = 0; i < 4; ++i) {
      labels[mesh.cells[c][i]].insert(mesh.labels[c]);
      if (mesh.neighbors[c][i] < 0)
        for (int k : kOutwardFace[i]) labels[mesh.cells[c][k]].insert(kAir);
    }
  std::map<VertexClass, int> counts;
  for (int threads : {1, 2}) {
    const auto classes =
        classify_vertices(mesh, material_surfaces(mesh, threads), points.size(), threads);
    for (size_t v = 0; v < points.size(); ++v) {
      const VertexClass expected = labels[v].size() > 1    ? VertexClass::kBorder
                                   : labels[v].count(kAir) ? VertexClass::kAirOnly
                                                           : VertexClass::kFloater;
      ASSERT_EQ(classes[v], expected) << "vertex " << v << ", " << threads << " threads";
      ++counts[classes[v]];
    }
  }
  EXPECT_EQ(counts.size(), 3u);  // every class is there
}

// The surface stages on 1, 2 and 3 threads: the same surfaces, the same stats to the bit, and
// the same labels after each repair.
TEST(SurfaceStages, GiveTheSameResultsOnAnyNumberOfThreads) {
  std::vector<Vec3> points;
  const TetMesh mesh = three_label_mesh(points);
  std::vector<Vec3> before = points;
  for (Vec3& p : before) p = p + Vec3{0.002, -0.001, 0.0015};
  const std::vector<uint8_t> flags(points.size(), 0);
  struct Result {
    std::vector<MaterialSurface> surfaces;
    std::vector<std::tuple<double, double, int64_t, int64_t, int64_t, double>> stats;
    std::vector<Label> gaps, shards, repaired;
  };
  const auto run = [&](int threads) {
    Result r;
    r.surfaces = material_surfaces(mesh, threads);
    for (const auto& [m, st] : material_stats(points, mesh, r.surfaces, {}, threads))
      r.stats.emplace_back(st.volume, st.area, st.components, st.euler_characteristic,
                           st.pinched_vertices, st.crease_p99_deg);
    TetMesh m = mesh;
    EXPECT_GT(close_thin_air(points, before, flags, m, 0.05, threads), 0u);
    r.gaps = m.labels;
    EXPECT_GT(remove_shards(m, 20, threads), 0u);
    r.shards = m.labels;
    EXPECT_GT(repair_surface(points, m, threads), 0u);
    r.repaired = m.labels;
    return r;
  };
  const Result one = run(1);
  ASSERT_EQ(one.stats.size(), 2u);
  EXPECT_GT(std::get<4>(one.stats[0]), 0);  // material 1 pinches: the fans are looked at
  for (int threads : {2, 3}) {
    const Result r = run(threads);
    ASSERT_EQ(r.surfaces.size(), one.surfaces.size());
    for (size_t s = 0; s < r.surfaces.size(); ++s) {
      EXPECT_EQ(r.surfaces[s].vertices, one.surfaces[s].vertices) << threads << " threads";
      EXPECT_EQ(r.surfaces[s].faces, one.surfaces[s].faces) << threads << " threads";
      EXPECT_EQ(r.surfaces[s].across, one.surfaces[s].across) << threads << " threads";
    }
    EXPECT_EQ(r.stats, one.stats) << threads << " threads";
    EXPECT_EQ(r.gaps, one.gaps) << threads << " threads";
    EXPECT_EQ(r.shards, one.shards) << threads << " threads";
    EXPECT_EQ(r.repaired, one.repaired) << threads << " threads";
  }
}

TEST(SurfaceRepair, MendsAnEdgeWhereOneMaterialMeetsItselfInTwoFans) {
  // Random points; around one interior edge, two cells that share no face become material.
  std::vector<Vec3> points;
  TetMesh mesh = random_air_mesh(7, points);
  bool made = false;
  for (size_t c = 0; c < mesh.size() && !made; ++c) {
    const uint32_t a = mesh.cells[c][0], b = mesh.cells[c][1];
    std::vector<int32_t> around;  // cells with edge (a, b)
    for (size_t d = 0; d < mesh.size(); ++d) {
      const auto& v = mesh.cells[d];
      if (std::count(v.begin(), v.end(), a) && std::count(v.begin(), v.end(), b))
        around.push_back(int32_t(d));
    }
    if (around.size() < 5) continue;
    for (int32_t d : around) {
      const auto& n = mesh.neighbors[c];
      if (int32_t(c) == d || std::count(n.begin(), n.end(), d)) continue;
      mesh.labels[c] = mesh.labels[d] = 1;
      made = true;
      break;
    }
  }
  ASSERT_TRUE(made);
  auto stats = material_stats(points, mesh, material_surfaces(mesh));
  ASSERT_FALSE(stats[1].closed);
  EXPECT_GT(repair_nonmanifold_edges(points, mesh), 0u);
  stats = material_stats(points, mesh, material_surfaces(mesh));
  EXPECT_TRUE(stats[1].closed);
  EXPECT_EQ(stats[1].components, 1);
}

TEST(SurfaceRepair, TwoCellsMeetingAtOneVertexArePinchedAndMended) {
  std::vector<Vec3> points;
  TetMesh mesh = random_air_mesh(3, points);
  std::vector<uint8_t> on_hull(points.size(), 0);
  for (size_t c = 0; c < mesh.size(); ++c)
    for (int f = 0; f < 4; ++f)
      if (mesh.neighbors[c][f] < 0)
        for (int k = 0; k < 4; ++k)
          if (k != f) on_hull[mesh.cells[c][k]] = 1;
  // Two cells with exactly one vertex in common, inside the hull.
  size_t first = 0, other = 0;
  for (size_t a = 0; a < mesh.size() && !other; ++a)
    for (size_t b = a + 1; b < mesh.size() && !other; ++b) {
      int shared = 0;
      uint32_t at = 0;
      for (uint32_t v : mesh.cells[b])
        if (std::count(mesh.cells[a].begin(), mesh.cells[a].end(), v)) ++shared, at = v;
      if (shared == 1 && !on_hull[at]) first = a, other = b;
    }
  ASSERT_GT(other, 0u);
  mesh.labels[first] = 1;
  auto stats = material_stats(points, mesh, material_surfaces(mesh));
  EXPECT_TRUE(stats[1].manifold());
  mesh.labels[other] = 1;
  stats = material_stats(points, mesh, material_surfaces(mesh));
  EXPECT_TRUE(stats[1].closed);
  EXPECT_EQ(stats[1].pinched_vertices, 1);
  EXPECT_FALSE(stats[1].manifold());
  EXPECT_EQ(stats[1].components, 2);
  // Mended: the smaller of the two cells, the cheapest piece of the vertex's star, is air.
  const auto cell_volume = [&](size_t c) {
    const auto& v = mesh.cells[c];
    return std::abs(signed_volume({points[v[0]], points[v[1]], points[v[2]], points[v[3]]}));
  };
  const size_t smaller = cell_volume(first) < cell_volume(other) ? first : other;
  EXPECT_EQ(repair_pinched_vertices(points, mesh), 1u);
  EXPECT_EQ(mesh.labels[smaller], kAir);
  stats = material_stats(points, mesh, material_surfaces(mesh));
  EXPECT_TRUE(stats[1].manifold());
  EXPECT_EQ(stats[1].components, 1);
}

TEST(Weathering, NormalizeRoundsACubeIntoASphereKeepingItsVolume) {
  const double h = 0.1;
  Simulation sim = simulation_of(normalize_cube(h));
  const auto frames = run_frames(sim, 12);
  expect_all_closed(frames);
  std::vector<double> sph;
  for (const auto& m : frames) sph.push_back(sphericity(m.materials.at(1)));
  EXPECT_NEAR(sph[0], 0.806, 0.01);
  for (size_t k = 1; k < sph.size(); ++k) EXPECT_GT(sph[k], sph[k - 1]) << "frame " << k;
  EXPECT_GT(sph.back(), 0.97);
  // Nearly kept: +3.3% with ten samples an edge (h = 0.1), +0.3% at h = 0.015.
  EXPECT_NEAR(frames.back().materials.at(1).volume, frames[0].materials.at(1).volume, 0.04);
}

TEST(Weathering, ErosionWearsTheSofterObjectFaster) {
  // Two equal spheres, the second three times as durable.
  const json objects = json::array({{{"shape", "sphere"}, {"radius", 0.5}, {"material", 1}},
                                    {{"shape", "sphere"},
                                     {"radius", 0.5},
                                     {"material", 2},
                                     {"durability", 3.0},
                                     {"transform", {{"translate", {1.4, 0, 0}}}}}});
  const Scene s =
      scene_of(objects, 0.1, {{"type", "weathering"}, {"mode", "erode"}, {"rate", 0.3}});
  Simulation sim = simulation_of(s);
  const auto frames = run_frames(sim, 10);
  expect_all_closed(frames);
  for (size_t k = 1; k < frames.size(); ++k)
    for (Label m : {1, 2})
      EXPECT_LT(frames[k].materials.at(m).volume, frames[k - 1].materials.at(m).volume + 1e-9);
  const double soft = frames[0].materials.at(1).volume - frames.back().materials.at(1).volume;
  const double hard = frames[0].materials.at(2).volume - frames.back().materials.at(2).volume;
  EXPECT_GT(soft, 0.05);
  EXPECT_GT(soft, 2 * hard);
}

TEST(Weathering, NoiseDurabilityIsBornWithAPointAndCarriedWithIt) {
  const Scene s =
      scene_of(kCube, 0.1,
               {{"type", "weathering"},
                {"durability", {{"type", "noise"}, {"scale", 0.3}, {"min", 0.3}, {"max", 1.0}}}});
  Simulation sim = simulation_of(s);
  std::map<uint64_t, float> born;
  const PointSet& p0 = sim.frame().points;
  for (size_t v = 0; v < p0.size(); ++v)
    if (p0.object[v] >= 0) {
      EXPECT_GE(p0.durability[v], 0.3f);
      EXPECT_LE(p0.durability[v], 1.0f);
      born[p0.ids[v]] = p0.durability[v];
    }
  const auto [lo, hi] = std::minmax_element(p0.durability.begin(), p0.durability.end());
  EXPECT_GT(*hi - *lo, 0.3f);  // the field varies over the cube
  for (int k = 0; k < 3; ++k) sim.step();
  const PointSet& p = sim.frame().points;
  size_t carried = 0;
  for (size_t v = 0; v < p.size(); ++v)
    if (const auto it = born.find(p.ids[v]); it != born.end()) {
      EXPECT_EQ(p.durability[v], it->second);
      ++carried;
    }
  EXPECT_GT(carried, born.size() / 2);
}

TEST(Resampling, PointCountsFollowTheSurfaceAreaOver50Frames) {
  const double h = 0.1;
  Simulation sim = simulation_of(normalize_cube(h));
  const auto frames = run_frames(sim, 50);
  expect_all_closed(frames);
  const double d0 = density(frames[0].materials.at(1), h);
  // Frame 0's Poisson-disk samples have surface edges up to 2 h; resampling splits those above
  // split_above h, so the density settles up to (2 / split_above)^2 above frame 0's.
  const double split = ResampleSettings{}.split_above, settled = (2 / split) * (2 / split);
  size_t merged = 0;
  for (const auto& m : frames) {
    const double d = density(m.materials.at(1), h);
    EXPECT_GT(d, 0.8 * d0) << "frame " << m.frame;
    EXPECT_LT(d, 1.1 * settled * d0) << "frame " << m.frame;
    merged += m.resample.merged;
  }
  EXPECT_GT(merged, 0u);  // the cube's area shrinks by a fifth: points must go
}

// The merge against its rule, point by point: points jittered by up to 0.3 about the nodes
// of a unit lattice (so a point closer than 0.6 to another is at a node next to its own, or a
// copy at its own), every 40th a second copy, in shuffled order, some kept in any case. The
// oracle looks at the 27 nodes around each point, in order; merge_close finds the points
// with a close one on the threads first, over more chunks than there are threads.
TEST(Resampling, TheMergeDropsExactlyThePointsCloseToOneKeptBeforeThem) {
  Rng rng(5);
  const int n = 44;
  struct Sample {
    int node[3];
    Vec3 at;
  };
  std::vector<Sample> samples;
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z) {
        const Vec3 at{x + rng.uniform(-0.3, 0.3), y + rng.uniform(-0.3, 0.3),
                      z + rng.uniform(-0.3, 0.3)};
        samples.push_back({{x, y, z}, at});
        if (samples.size() % 40 == 0) samples.push_back({{x, y, z}, at});
      }
  for (size_t k = samples.size() - 1; k > 0; --k)
    std::swap(samples[k], samples[rng.next() % (k + 1)]);
  std::vector<Vec3> points;
  std::vector<uint8_t> kept;
  for (const Sample& s : samples) points.push_back(s.at), kept.push_back(rng.next() % 20 == 0);
  const double r = 0.6;
  std::vector<std::vector<size_t>> at_node(size_t(n) * n * n);  // the kept ones so far
  std::vector<uint8_t> expected(points.size(), 0);
  size_t crowded_kept = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    const int* c = samples[k].node;
    bool close = false;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const int x = c[0] + dx, y = c[1] + dy, z = c[2] + dz;
          if (x < 0 || y < 0 || z < 0 || x >= n || y >= n || z >= n) continue;
          for (size_t j : at_node[(size_t(x) * n + y) * n + z])
            close = close || dot(points[j] - points[k], points[j] - points[k]) < r * r;
        }
    expected[k] = close && !kept[k];
    crowded_kept += close && kept[k];
    if (!expected[k]) at_node[(size_t(c[0]) * n + c[1]) * n + c[2]].push_back(k);
  }
  const size_t dropped = size_t(std::count(expected.begin(), expected.end(), 1));
  EXPECT_GT(dropped, 2000u);
  EXPECT_GT(crowded_kept, 50u);
  ASSERT_GT(points.size(), 2 * size_t(kOrderedChunk));
  for (int threads : {1, 2}) EXPECT_EQ(merge_close(points, kept, r, threads), expected) << threads;
}

namespace {

// A sphere of radius 0.5 among the air lattice, whose object points all move away from the
// origin by half their distance in one frame (its surface edges grow by half).
class Grow final : public Motion {
 public:
  MovedPoints advance(const MotionInput& in) override {
    MovedPoints out;
    const PointSet& p = in.frame.points;
    for (size_t v = 0; v < p.size(); ++v)
      keep_point(out, p, v, p.object[v] >= 0 ? 1.5 * p.positions[v] : p.positions[v]);
    return out;
  }
};

Scene growing_sphere_scene() {
  return scene_of(json::array({{{"shape", "sphere"}, {"radius", 0.5}, {"material", 1}}}), 0.1,
                  {{"type", "jitter"}}, 0.6);
}

Simulation growing_sphere(const Scene& s) {
  return Simulation(initial_frame(s, 2), std::make_unique<Grow>(), make_locator("walk"), 2,
                    Resampler(s.resample, s.spacing, lattice_clearance(s)));
}

}  // namespace

// A long edge of the growing sphere (radius 0.5 -> 0.75) gets a new point on the sphere
// through its ends (curved_midpoint), not at its midpoint, which lies inside by L^2 / (8 R):
// at least 6.7e-3 (the shortest edge split is 2 h), against the 2e-3 allowed here on average
// (the coarse mesh's vertex normals are a few degrees off). Its previous position moves with
// the edge's ends: by their mean displacement, half the midpoint of their previous positions
// (radially, 0.25 less the chord's sag).
TEST(Resampling, ALongSurfaceEdgeGetsAPointOnTheSmoothSurfaceWithAPreviousPosition) {
  const Scene s = growing_sphere_scene();
  Simulation sim = growing_sphere(s);
  const size_t before = sim.frame().points.size();
  uint64_t first_new_id = 0;
  for (uint64_t id : sim.frame().points.ids) first_new_id = std::max(first_new_id, id + 1);
  const FrameMetrics m = sim.step();
  EXPECT_GT(m.resample.inserted, 100u);
  EXPECT_GT(m.resample.lattice_removed, 0u);  // the lattice points the sphere grew into
  const auto& p = sim.frame().points;
  EXPECT_GT(p.size(), before);
  const auto& prev = sim.previous_positions();
  size_t created = 0;
  double off_sphere = 0;
  for (size_t v = 0; v < p.size(); ++v) {
    if (p.object[v] < 0) continue;
    if (p.ids[v] < first_new_id) {
      EXPECT_NEAR(norm(p.positions[v]), 1.5 * norm(prev[v]), 1e-9);
    } else {
      ++created;
      off_sphere += std::fabs(norm(p.positions[v]) - 0.75);
      EXPECT_NEAR(norm(p.positions[v]), 0.75, 8e-3);
      const Vec3 d = p.positions[v] - prev[v];
      EXPECT_NEAR(norm(d), 0.25, 8e-3);
      EXPECT_LT(norm(cross(d / norm(d), p.positions[v] / norm(p.positions[v]))), 0.03);
    }
  }
  EXPECT_GT(created, 100u);
  EXPECT_LT(off_sphere / double(created), 2e-3) << created;
  EXPECT_TRUE(m.materials.at(1).closed);
}

// Beside a cube's edge the new points stay on its flat faces: an end on the crease has the
// mean normal of its two faces, and curving toward it (before) put points up to 0.19 h out
// of the face. A translated cube of spacing 0.12 gets its new points in the first frame.
TEST(Resampling, NewPointsBesideACubesEdgeStayOnItsFaces) {
  const Scene s = scene_of(json::array({{{"shape", "box"}, {"size", {1, 1, 1}}, {"material", 1}}}),
                           0.12, {{"type", "rigid"}, {"translate_per_frame", {0.01, 0, 0}}});
  Simulation sim = simulation_of(s);
  size_t inserted = 0;
  for (int f = 1; f <= 3; ++f) inserted += sim.step().resample.inserted;
  EXPECT_GT(inserted, 5u);
  double off = 0;
  for (const MaterialSurface& m : sim.surfaces())
    for (uint32_t v : m.vertices) {
      const Vec3 p = sim.frame().points.positions[v] - Vec3{0.03, 0, 0};
      off = std::max(off,
                     std::fabs(std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}) - 0.5));
    }
  EXPECT_LT(off, 1e-9 * s.spacing);
}

// With "split_at": "midpoint", the new point is the edge's midpoint, inside the sphere.
TEST(Resampling, SplitAtMidpointPutsTheNewPointOnTheChord) {
  Scene s = growing_sphere_scene();
  s.resample.split_on_curve = false;
  Simulation sim = growing_sphere(s);
  uint64_t first_new_id = 0;
  for (uint64_t id : sim.frame().points.ids) first_new_id = std::max(first_new_id, id + 1);
  sim.step();
  const auto& p = sim.frame().points;
  const auto& prev = sim.previous_positions();
  for (size_t v = 0; v < p.size(); ++v)
    if (p.object[v] >= 0 && p.ids[v] >= first_new_id) {
      EXPECT_LT(norm(p.positions[v]), 0.75 - 5e-3);
      EXPECT_NEAR(norm(p.positions[v]), 1.5 * norm(prev[v]), 1e-9);
    }
}

// The air lattice's upkeep against brute force: after a sphere grows by half into the
// lattice, exactly the lattice points closer than the clearance to an object point are gone
// (the upkeep answers most of them with a bit mask before its hash grid).
TEST(Resampling, TheLatticePointsCloserThanTheClearanceToAnObjectPointAreExactlyTheOnesRemoved) {
  const Scene s = growing_sphere_scene();
  const double clearance = lattice_clearance(s);
  Simulation sim = growing_sphere(s);
  const PointSet before = sim.frame().points;
  const FrameMetrics m = sim.step();
  const PointSet& after = sim.frame().points;
  std::vector<Vec3> objects;  // as the upkeep saw them: moved, split and merged
  for (size_t v = 0; v < after.size(); ++v)
    if (!(after.flags[v] & kLatticePoint)) objects.push_back(after.positions[v]);
  const auto near = [&](Vec3 q) {
    for (const Vec3& o : objects)
      if (dot(q - o, q - o) < clearance * clearance) return true;
    return false;
  };
  size_t expected = 0;
  for (size_t v = 0; v < before.size(); ++v)
    expected += (before.flags[v] & kLatticePoint) && near(before.positions[v]);
  EXPECT_GT(expected, 0u);
  EXPECT_EQ(m.resample.lattice_removed, expected);
  EXPECT_EQ(m.resample.lattice_restored, 0u);
  for (size_t v = 0; v < after.size(); ++v)
    if (after.flags[v] & kLatticePoint) EXPECT_FALSE(near(after.positions[v])) << "point " << v;
}

TEST(Collision, TwoSpheresOfOneMaterialMergeAndSplit) {
  const Scene s = load_scene("two_spheres_collision");
  Simulation sim = simulation_of(s);
  std::set<uint64_t> shared;
  std::vector<int64_t> components;
  for (int k = 0; k <= s.frames; ++k) {
    const FrameMetrics m = k ? sim.step() : sim.measure();
    ASSERT_EQ(m.materials.count(1), 1u);
    EXPECT_TRUE(m.materials.at(1).closed) << "frame " << k;
    components.push_back(m.materials.at(1).components);
    const PointSet& p = sim.frame().points;
    for (size_t v = 0; v < p.size(); ++v) {
      if (shared.count(p.ids[v])) EXPECT_TRUE(p.flags[v] & kShared) << "id " << p.ids[v];
      if (p.flags[v] & kShared) shared.insert(p.ids[v]);
    }
  }
  EXPECT_GT(shared.size(), 50u);
  // Apart, then one piece for a while, then apart again.
  EXPECT_EQ(components.front(), 2);
  for (size_t k = components.size() - 10; k < components.size(); ++k) EXPECT_EQ(components[k], 2);
  size_t longest_merged = 0;
  for (size_t k = 0, run = 0; k < components.size(); ++k) {
    run = components[k] == 1 ? run + 1 : 0;
    longest_merged = std::max(longest_merged, run);
  }
  EXPECT_GE(longest_merged, 15u);
}

TEST(Collision, TwoMaterialsStayClosedWhileTheyOverlap) {
  const json objects = json::array({{{"shape", "sphere"},
                                     {"radius", 0.5},
                                     {"material", 1},
                                     {"transform", {{"translate", {-0.7, 0, 0}}}}},
                                    {{"shape", "sphere"},
                                     {"radius", 0.5},
                                     {"material", 2},
                                     {"transform", {{"translate", {0.7, 0.1, 0}}}}}});
  const Scene s = scene_of(
      objects, 0.1,
      {{"type", "collision"}, {"resolve", "first"}, {"velocities", {{0.03, 0, 0}, {-0.03, 0, 0}}}});
  Simulation sim = simulation_of(s);
  const auto frames = run_frames(sim, 25);
  expect_all_closed(frames);
  EXPECT_GT(frames.back().shared, 0u);
  for (const auto& m : frames) EXPECT_EQ(m.materials.size(), 2u) << "frame " << m.frame;
}

TEST(Motion, ScenesNameRegisteredMotions) {
  const auto types = motion_types();
  for (const char* t : {"rigid", "jitter", "weathering", "collision"})
    EXPECT_TRUE(std::count(types.begin(), types.end(), t)) << t;
  class Still final : public Motion {
   public:
    MovedPoints advance(const MotionInput& in) override {
      MovedPoints out;
      for (size_t v = 0; v < in.frame.points.size(); ++v)
        keep_point(out, in.frame.points, v, in.frame.points.positions[v]);
      return out;
    }
  };
  register_motion("still", [](const Scene&, const JsonReader& r) {
    r.only_keys({"type"});
    return std::make_unique<Still>();
  });
  const Scene s = scene_of(kCube, 0.15, {{"type", "still"}});
  Simulation sim(initial_frame(s, 2), make_motion(s, "test scene"), make_locator("walk"), 2);
  const Frame before = sim.frame();
  sim.step();
  EXPECT_EQ(sim.frame().mesh.labels, before.mesh.labels);
}

// A motion that gives two points one id is a programming error the step reports, whether the
// ids are the frame's own (below a few times the point count) or any 64-bit values.
TEST(Motion, TwoPointsWithOneIdAreRefused) {
  class SameId final : public Motion {
   public:
    explicit SameId(uint64_t id) : id_(id) {}
    MovedPoints advance(const MotionInput& in) override {
      MovedPoints out;
      for (size_t v = 0; v < in.frame.points.size(); ++v)
        keep_point(out, in.frame.points, v, in.frame.points.positions[v]);
      out.points.ids[3] = out.points.ids[7] = id_;
      return out;
    }

   private:
    uint64_t id_;
  };
  const Scene s = scene_of(kCube, 0.15, {{"type", "rigid"}});
  for (uint64_t id : {uint64_t(5), uint64_t(1) << 60}) {
    Simulation sim(initial_frame(s, 1), std::make_unique<SameId>(id), make_locator("walk"), 1);
    try {
      sim.step();
      ADD_FAILURE() << "two points with id " << id << " accepted";
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find("the same point id twice"), std::string::npos);
    }
  }
}

TEST(Motion, BadMotionParametersAreInputErrors) {
  auto refused = [](json motion, const std::string& fragment) {
    try {
      const Scene s = scene_of(kCube, 0.15, motion);
      make_motion(s, "test scene");
      ADD_FAILURE() << "accepted " << motion.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  refused({{"type", "weathering"}, {"mode", "melt"}}, "unknown mode 'melt'");
  refused({{"type", "weathering"}, {"rate", 0.9}}, "rate: must be in (0, 0.5]");
  refused({{"type", "weathering"}, {"smoothing", -1}}, "smoothing: must be in [0, 20]");
  refused({{"type", "weathering"}, {"durability", {{"type", "noise"}, {"min", 2}, {"max", 1}}}},
          "must not be less than min");
  refused({{"type", "weathering"}, {"durability", {{"type", "marble"}}}}, "unknown durability");
  refused({{"type", "collision"}, {"velocities", {{0.01, 0, 0}, {0, 0, 0}}}}, "one [x, y, z]");
  refused({{"type", "collision"}, {"velocities", {{1.0, 0, 0}}}}, "more than half a spacing");
  refused({{"type", "collision"}, {"velocities", {{0.01, 0, 0}}}, {"resolve", "second"}},
          "resolve: names object 1");
  refused({{"type", "collision"}, {"velocities", {"fast"}}}, "must be [x, y, z]");
  refused({{"type", "melt"}}, "unknown motion 'melt' (known: collision, jitter, rigid,");
}
