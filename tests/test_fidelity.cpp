// Velocity fields, Zalesak's slotted sphere, the step limit, shards and the surface-fidelity
// figures of `ddmesh bench enright|zalesak`.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <tuple>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/random.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/motion/collision.hpp"
#include "ddmesh/motion/velocity_field.hpp"
#include "ddmesh/remesh/delaunay.hpp"
#include "ddmesh/surface/fidelity.hpp"
#include "ddmesh/surface/repair.hpp"
#include "test_support.hpp"

using namespace ddmesh;
using json = nlohmann::json;

namespace {

// Enright's sphere (radius 0.15 at 0.35) in the unit cube at spacing h.
Scene sphere_scene(double h, json motion) {
  return parse_scene(test_support::sphere_in_unit_cube(h, motion), "test scene");
}

// The frame's surfaces as one triangle list over its positions.
std::vector<std::array<uint32_t, 3>> faces_of(const std::vector<MaterialSurface>& surfaces) {
  std::vector<std::array<uint32_t, 3>> F;
  for (const MaterialSurface& s : surfaces)
    for (const auto& f : s.faces)
      F.push_back({s.vertices[f[0]], s.vertices[f[1]], s.vertices[f[2]]});
  return F;
}

}  // namespace

// Each field's path comes back at T: the deformations reverse at T/2, the rotation turns once.
TEST(VelocityField, PathsComeBackAfterOnePeriod) {
  for (Field field : {Field::kEnright, Field::kVortex, Field::kRotation}) {
    VelocityFieldParams p;
    p.field = field;
    for (const Vec3 x : {Vec3{0.35, 0.35, 0.35}, Vec3{0.45, 0.7, 0.55}, Vec3{0.2, 0.6, 0.3}}) {
      const Vec3 half = integrate_path(p, x, 0, 1.5, 600);
      EXPECT_GT(norm(half - x), 0.01) << field_names()[int(field)];  // it did move
      EXPECT_LT(norm(integrate_path(p, half, 1.5, 3, 600) - x), 1e-6) << field_names()[int(field)];
    }
  }
  // Zalesak's rotation takes the top of the unit square's circle to its bottom in T/2.
  VelocityFieldParams r;
  r.field = Field::kRotation;
  const Vec3 y = integrate_path(r, {0.5, 0.75, 0.5}, 0, 1.5, 300);
  EXPECT_LT(norm(y - Vec3{0.5, 0.25, 0.5}), 1e-7);
}

// The motion moves every object point along its RK4 path and no air lattice point.
TEST(VelocityField, ObjectPointsFollowTheFieldAndTheAirLatticeStays) {
  const Scene s = sphere_scene(0.05, {{"type", "velocity_field"}, {"field", "enright"}});
  Simulation sim(s, "test scene", SimulationSettings{});
  const PointSet before = sim.frame().points;
  const auto motion = make_motion(s, "test scene");
  const MovedPoints m = motion->advance({sim.frame(), sim.surfaces(), 1});
  const VelocityFieldParams p{Field::kEnright, 3, 3.0 / 20, 2};
  size_t moved = 0;
  for (size_t v = 0; v < before.size(); ++v) {
    const Vec3 want = before.flags[v] & kLatticePoint
                          ? before.positions[v]
                          : integrate_path(p, before.positions[v], 0, p.dt, p.substeps);
    EXPECT_EQ(m.points.positions[v], want);
    moved += !(before.flags[v] & kLatticePoint);
  }
  EXPECT_GT(moved, 50u);
}

TEST(VelocityField, BadParametersAreInputErrors) {
  const auto refused = [](json motion, const std::string& fragment) {
    try {
      make_motion(sphere_scene(0.05, motion), "test scene");
      ADD_FAILURE() << "accepted " << motion.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const auto field = [](const char* key, json value) {
    json j = {{"type", "velocity_field"}, {"field", "enright"}};
    j[key] = value;
    return j;
  };
  refused({{"type", "velocity_field"}}, "field: missing (one of: enright, vortex, rotation)");
  refused({{"type", "velocity_field"}, {"field", "swirl"}}, "unknown field 'swirl'");
  refused(field("period", 0), "period: must be positive");
  refused(field("period", -3), "period: must be positive");
  refused(field("dt", "fast"), "dt");
  refused(field("substeps", 0), "substeps: must be in [1, 1000]");
  refused(field("speed", 2), "speed");
}

// The slotted sphere: its volume against a grid count of its inside, its samples and feature
// points on its surface with outward normals.
TEST(SlottedSphere, VolumeSamplesAndRimsAreThoseOfItsShape) {
  const auto solid = make_slotted_sphere(0.15, 0.05, 0.25, Transform{{0.5, 0.75, 0.5}, {}, 1});
  const int n = 240;
  int64_t inside = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        inside += solid->contains(
            {0.35 + 0.3 * (i + 0.5) / n, 0.6 + 0.3 * (j + 0.5) / n, 0.35 + 0.3 * (k + 0.5) / n});
  EXPECT_NEAR(double(inside) * std::pow(0.3 / n, 3), solid->volume(), 2e-3 * solid->volume());
  EXPECT_LT(solid->volume(), 4.0 / 3.0 * M_PI * std::pow(0.15, 3) * 0.95);  // the slot is cut
  Rng rng(3);
  int in_slot = 0;
  for (int t = 0; t < 2000; ++t) {
    const SurfacePoint s = solid->sample_surface(rng);
    EXPECT_NEAR(solid->signed_distance(s.position), 0, 1e-12);
    EXPECT_GT(solid->signed_distance(s.position + 1e-4 * s.normal), 0);
    in_slot += std::fabs(s.position.x - 0.5) <= 0.025 + 1e-12;
  }
  EXPECT_GT(in_slot, 100);  // the slot's walls and ceiling are sampled too
  for (const Vec3& p : solid->feature_points(0.01))
    EXPECT_NEAR(solid->signed_distance(p), 0, 1e-12);
}

// A motion that moves a point farther than the relabel can follow is refused before it is
// remeshed, naming the point and the limit; the simulation stays at its frame.
TEST(StepLimit, ATooLongStepIsRefusedAndTheSimulationKeepsItsFrame) {
  const Scene s = sphere_scene(0.05, {{"type", "rigid"}, {"translate_per_frame", {0.12, 0, 0}}});
  EXPECT_NEAR(max_step(s), 0.75 * 3 * 0.05, 1e-15);
  Simulation sim(s, "test scene", SimulationSettings{});
  try {
    sim.step();
    ADD_FAILURE() << "a step of 0.12 was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("by 0.12 in one frame"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("more than the relabel can follow (0.1125"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(sim.index(), 0);
  const Scene slow = sphere_scene(0.05, {{"type", "rigid"}, {"translate_per_frame", {0.1, 0, 0}}});
  Simulation ok(slow, "test scene", SimulationSettings{});
  EXPECT_NO_THROW(ok.step());
}

// A velocity field's frame too long for the relabel is run as substeps, each through every
// stage: after the same time it has the surface of a run of that many more frames, and its
// previous positions are those at the frame's start. The Enright sphere at h 0.05 (lattice
// 0.15, limit 0.1125; the field's speed is up to about 2): 5 frames of 0.15 time each, against
// 20 of 0.0375 that need no substeps, both in RK4 steps of at most 0.01875.
TEST(StepLimit, AVelocityFieldsLongFrameRunsAsSubstepsOfEveryStage) {
  const json field = {{"type", "velocity_field"}, {"field", "enright"}, {"period", 3}};
  json fast = field, slow = field;
  fast["dt"] = 0.15, fast["substeps"] = 8;
  slow["dt"] = 0.0375, slow["substeps"] = 2;
  const Scene a = sphere_scene(0.05, fast), b = sphere_scene(0.05, slow);
  Simulation long_frames(a, "test scene", SimulationSettings{});
  Simulation short_frames(b, "test scene", SimulationSettings{});
  int substepped = 0;
  for (int k = 1; k <= 5; ++k) {
    const Frame before = long_frames.frame();
    const FrameMetrics m = long_frames.step();
    substepped += m.substeps > 1;
    EXPECT_LE(m.substeps, 6) << "frame " << k;
    EXPECT_EQ(m.to_json()["substeps"], m.substeps);
    // Every point that was there at the frame's start has that position as its previous one.
    std::map<uint64_t, Vec3> was;
    for (size_t i = 0; i < before.points.size(); ++i)
      was[before.points.ids[i]] = before.points.positions[i];
    const Frame& now = long_frames.frame();
    size_t checked = 0;
    for (size_t i = 0; i < now.points.size(); ++i)
      if (auto it = was.find(now.points.ids[i]); it != was.end()) {
        EXPECT_EQ(long_frames.previous_positions()[i], it->second) << "point " << i;
        ++checked;
      }
    EXPECT_GT(checked, now.points.size() / 2);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(short_frames.step().substeps, 1);
  }
  EXPECT_GE(substepped, 3);  // the field is fastest at t = 0, slowest at T/2 = 1.5
  // The points of frame 0 that both runs kept followed the same paths (to RK4's error).
  std::map<uint64_t, Vec3> at;
  for (size_t i = 0; i < short_frames.frame().points.size(); ++i)
    at[short_frames.frame().points.ids[i]] = short_frames.frame().points.positions[i];
  const uint64_t frame_zero_ids =
      Simulation(a, "test scene", SimulationSettings{}).frame().points.size();
  size_t compared = 0;
  for (size_t i = 0; i < long_frames.frame().points.size(); ++i) {
    const uint64_t id = long_frames.frame().points.ids[i];
    if (auto it = at.find(id); id < frame_zero_ids && it != at.end()) {
      EXPECT_LT(norm(long_frames.frame().points.positions[i] - it->second), 1e-5) << "id " << id;
      ++compared;
    }
  }
  EXPECT_GT(compared, 300u);
  // And the same surface, within a percent of its volume, in one piece.
  const MaterialStats va = long_frames.measure().materials.at(1),
                      vb = short_frames.measure().materials.at(1);
  EXPECT_NEAR(va.volume, vb.volume, 0.01 * vb.volume);
  EXPECT_EQ(va.components, 1);
  EXPECT_TRUE(va.closed);
}

// `ddmesh run` stops with exit 2 at the frame it cannot follow and says so in run.json.
TEST(StepLimit, TheCommandLineSaysWhichFrameItCouldNotFollow) {
  const auto dir = test_support::temp_dir("step_limit");
  std::ofstream(dir / "fast.json")
      << json{{"spacing", 0.1},
              {"objects", {{{"shape", "sphere"}, {"radius", 0.5}, {"material", 1}}}},
              {"motion", {{"type", "rigid"}, {"translate_per_frame", {0.01, 0, 0}}}}}
             .dump();
  std::ofstream(dir / "faster.json")
      << json{{"spacing", 0.1},
              {"objects", {{{"shape", "sphere"}, {"radius", 0.5}, {"material", 1}}}},
              {"motion", {{"type", "rigid"}, {"translate_per_frame", {0.3, 0, 0}}}}}
             .dump();
  EXPECT_EQ(test_support::run("run " + (dir / "fast.json").string() + " --frames 2 --quiet --out " +
                              (dir / "a").string())
                .code,
            0);
  const auto r = test_support::run("run " + (dir / "faster.json").string() +
                                   " --frames 2 --quiet --out " + (dir / "b").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("ddmesh: error: frame 1: the motion moved point"), std::string::npos)
      << r.output;
  const json run = json::parse(std::ifstream(dir / "b" / "run.json"));
  EXPECT_EQ(run["status"], "failed");
  EXPECT_NE(run["error"].get<std::string>().find("more than the relabel can follow"),
            std::string::npos);
}

// Shards: a one-cell splinter in the air and a one-cell bubble in the object go back to the
// label around them; a material's only piece stays, however small.
TEST(Shards, ASplinterAndABubbleGoAndALoneSmallPieceStays) {
  const Scene s = sphere_scene(0.05, {{"type", "jitter"}});
  Simulation sim(s, "test scene", SimulationSettings{});
  TetMesh mesh = sim.frame().mesh;
  const auto& P = sim.frame().points.positions;
  const auto centroid = [&](size_t c) {
    const auto& t = mesh.cells[c];
    return 0.25 * (P[t[0]] + P[t[1]] + P[t[2]] + P[t[3]]);
  };
  // An air cell far from the sphere whose neighbors are all air, and an object cell deep in it.
  int32_t splinter = -1, bubble = -1, lone = -1;
  for (size_t c = 0; c < mesh.size(); ++c) {
    bool same = true;
    for (int32_t n : mesh.neighbors[c]) same = same && n >= 0 && mesh.labels[n] == mesh.labels[c];
    if (!same) continue;
    const double r = norm(centroid(c) - Vec3{0.35, 0.35, 0.35});
    if (mesh.labels[c] == kAir && r > 0.5 && splinter < 0)
      splinter = int32_t(c);
    else if (mesh.labels[c] == kAir && r > 0.5 && splinter >= 0 && lone < 0 &&
             norm(centroid(c) - centroid(splinter)) > 0.2)
      lone = int32_t(c);
    if (mesh.labels[c] == 1 && r < 0.07 && bubble < 0) bubble = int32_t(c);
  }
  ASSERT_GE(splinter, 0);
  ASSERT_GE(bubble, 0);
  ASSERT_GE(lone, 0);
  const std::vector<Label> labels = mesh.labels;
  mesh.labels[splinter] = 1;
  mesh.labels[bubble] = kAir;
  mesh.labels[lone] = 2;  // material 2's only piece
  EXPECT_EQ(remove_shards(mesh, 50), 2u);
  EXPECT_EQ(mesh.labels[splinter], kAir);
  EXPECT_EQ(mesh.labels[bubble], 1);
  EXPECT_EQ(mesh.labels[lone], 2);
  mesh.labels[lone] = kAir;
  EXPECT_EQ(mesh.labels, labels);
  EXPECT_EQ(remove_shards(mesh, 50), 0u);  // the sphere itself is no shard
}

// The figures of frame 0's sphere: its volume and distance from the solid, one piece, a low
// crease; with a second sphere, two pieces and half the faces off the largest.
TEST(SurfaceFidelity, FigureOfASampledSphere) {
  const Scene s = sphere_scene(0.02, {{"type", "jitter"}});
  Simulation sim(s, "test scene", SimulationSettings{});
  const auto& P = sim.frame().points.positions;
  auto F = faces_of(sim.surfaces());
  const Solid& exact = *s.objects[0].solid;
  const SurfaceFidelity f = surface_fidelity(P, F, exact);
  EXPECT_NEAR(f.volume / exact.volume(), 0.99, 0.01);  // the polyhedron lies inside
  EXPECT_LT(f.rms_distance, 0.1 * s.spacing);
  EXPECT_LT(f.max_distance, 0.3 * s.spacing);
  EXPECT_EQ(f.pieces, 1);
  EXPECT_EQ(f.stray_share(), 0);
  EXPECT_GT(f.crease_p99_deg, 2);
  EXPECT_LT(f.crease_p99_deg, 25);
  std::vector<Vec3> two = P;
  for (const Vec3& p : P) two.push_back(p + Vec3{0.4, 0, 0});
  const size_t n = F.size();
  for (size_t k = 0; k < n; ++k)
    F.push_back(
        {F[k][0] + uint32_t(P.size()), F[k][1] + uint32_t(P.size()), F[k][2] + uint32_t(P.size())});
  const SurfaceFidelity g = surface_fidelity(two, F, exact);
  EXPECT_EQ(g.pieces, 2);
  EXPECT_DOUBLE_EQ(g.stray_share(), 0.5);
  EXPECT_NEAR(g.volume, 2 * f.volume, 1e-12);
}

// `ddmesh bench zalesak` on a coarse grid: ddmesh keeps the slotted sphere whole through a
// turn, and OpenVDB's row (when built with it) is in the same JSON.
TEST(FidelityBench, ZalesakKeepsTheSlottedSphereThroughATurn) {
  const auto dir = test_support::temp_dir("bench_zalesak");
  const auto r = test_support::run("bench zalesak --h 0.025 --frames 90 --threads 1 --json " +
                                   (dir / "z.json").string() + " --pictures " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(std::ifstream(dir / "z.json"));
  ASSERT_GE(j["results"].size(), 1u);
  const json& d = j["results"][0];
  EXPECT_EQ(d["method"], "ddmesh");
  EXPECT_NEAR(d["end"]["volume_share"].get<double>(), 1.0, 0.03);
  EXPECT_LT(d["end"]["rms_distance_h"].get<double>(), 0.3);
  EXPECT_EQ(d["end"]["pieces"], 1);
  EXPECT_TRUE(std::filesystem::exists(dir / "zalesak.png"));
#ifdef DDMESH_HAVE_OPENVDB
  ASSERT_EQ(j["results"].size(), 2u);
  EXPECT_EQ(j["results"][1]["method"], "openvdb");
#endif
}

// The demo's exact shape: two spheres of radius 0.5 at frame 0; at frame 200 the first (the
// orange, centre (-1.1, 0.25, 0) + 200 (0.011, 0, 0)) has lost the slab the second swept
// through it (its axis 0.5 below the centre): a point 0.4 above the centre is 0.1 inside it,
// one 0.4 below lies in the bite, 0.4 from the swept sphere's surface, and the bite's rim is
// a sharp edge.
TEST(CollisionShape, TheDemosSpheresAndTheBiteOneLeavesInTheOther) {
  const Scene demo = load_scene("demo");
  EXPECT_NEAR(CollisionShape(demo, 0).volume(0.01), 2 * 4.0 / 3 * std::numbers::pi * 0.125, 2e-3);
  const CollisionShape end(demo, 200);
  const Vec3 centre{-1.1 + 200 * 0.011, 0.25, 0};
  EXPECT_NEAR(end.signed_distance(centre + Vec3{0, 0.4, 0}), -0.1, 1e-9);
  EXPECT_NEAR(end.signed_distance(centre + Vec3{0, -0.4, 0}), 0.4, 1e-9);
  EXPECT_NEAR(end.signed_distance(Vec3{1.1 - 200 * 0.011, -0.25, 0}), -0.5, 1e-9);
  // The rim where the sphere meets the bite: y = -0.25, z = sqrt(0.25 - 0.0625) in its plane.
  const Vec3 rim = centre + Vec3{0, -0.25, std::sqrt(0.1875)};
  EXPECT_TRUE(end.at_edge(rim, 0.02));
  EXPECT_FALSE(end.at_edge(centre + Vec3{0, 0.5, 0}, 0.02));  // the sphere, far from the bite
  EXPECT_LT(end.volume(0.01), 0.85);                          // less the slab the other took
  EXPECT_THROW(CollisionShape(load_scene("torus"), 0), InputError);
}

// `ddmesh bench collision` on two_spheres_collision: its surface follows the exact shape in
// every measured frame, its volume (which falls by a fifth, the slab the second sphere takes
// from the first) too; through the merge (frame 40) its creases beyond 2 h of the exact
// shape's edges stay those of a sampled sphere, while at those edges they are sharp.
TEST(CollisionBench, TwoSpheresFollowTheExactShapeOfTheirMotion) {
  const auto dir = test_support::temp_dir("bench_collision");
  const auto r =
      test_support::run("bench collision --scene two_spheres_collision --every 10 --json " +
                        (dir / "c.json").string() + " --pictures " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(std::ifstream(dir / "c.json"));
  ASSERT_EQ(j["results"].size(), 11u);
  for (const json& row : j["results"]) {
    SCOPED_TRACE(row.dump());
    EXPECT_NEAR(row["volume"].get<double>() / row["exact_volume"].get<double>(), 1.0, 0.02);
    EXPECT_LT(row["rms_distance_h"].get<double>(), 0.4);
    if (row["frame"].get<int>() <= 40) EXPECT_LT(row["smooth_crease_p99_deg"].get<double>(), 12);
  }
  const json& merged = j["results"][4];
  EXPECT_GT(merged["crease_p99_deg"].get<double>(), 60);
  EXPECT_GT(merged["edge_share"].get<double>(), 0.05);
  EXPECT_LT(j["results"][10]["exact_volume"].get<double>(), 0.85);
  EXPECT_EQ(j["results"][10]["pieces"], 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "two_spheres_collision_collision.png"));
}

// Thin air: two slabs of one material (spacing 1), an air gap between them one layer of cells.
// Closing from 0.4 to 0.2, the gap fills from its sides; opening from 0.1 to 0.2 it stays, as
// it does with lattice points at its corners or a threshold of 0.
TEST(ThinAir, AClosingGapThinnerThanTheResolutionFillsAndAnOpeningOneStays) {
  // Points on the planes z = -g/2 and z = +g/2, on a jittered 6 x 6 grid of spacing 1.
  const auto slabs = [](double gap, double jitter) {
    std::vector<Vec3> p;
    Rng rng(5);
    for (int side = -1; side <= 1; side += 2)
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
          p.push_back({i + jitter * rng.uniform(-1, 1), j + jitter * rng.uniform(-1, 1),
                       side * (0.5 * gap + 1.5)});
    for (int side = -1; side <= 1; side += 2)
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
          p.push_back({i + 0.5 + jitter * rng.uniform(-1, 1), j + 0.5 + jitter * rng.uniform(-1, 1),
                       side * 0.5 * gap});
    return p;
  };
  for (const auto& [gap_then, gap_now, closes] :
       {std::tuple{0.4, 0.2, true}, std::tuple{0.1, 0.2, false}}) {
    const std::vector<Vec3> now = slabs(gap_now, 0.1), then = slabs(gap_then, 0.1);
    Tetrahedralization t = delaunay_tetrahedralize(now);
    ASSERT_EQ(t.kept.size(), now.size());
    TetMesh& mesh = t.mesh;
    const auto& P = now;
    mesh.labels.assign(mesh.size(), kAir);
    size_t gap_cells = 0;
    for (size_t c = 0; c < mesh.size(); ++c) {  // material outside the gap, air inside it
      const auto& v = mesh.cells[c];
      const double z = 0.25 * (P[v[0]].z + P[v[1]].z + P[v[2]].z + P[v[3]].z);
      mesh.labels[c] = std::fabs(z) > 0.5 * gap_now ? 1 : kAir;
      gap_cells += mesh.labels[c] == kAir;
    }
    ASSERT_GT(gap_cells, 20u);
    const std::vector<uint8_t> no_lattice(P.size(), 0);
    TetMesh filled = mesh;
    const size_t n = close_thin_air(P, then, no_lattice, filled, 0.3);
    if (closes)  // those beside the slabs, in one pass (the others in the frames after)
      EXPECT_GT(n, gap_cells / 10) << "of " << gap_cells;
    else
      EXPECT_EQ(n, 0u);
    if (closes) {  // lattice points at the corners keep it: that air is resolved
      TetMesh kept = mesh;
      EXPECT_EQ(close_thin_air(P, then, std::vector<uint8_t>(P.size(), 1), kept, 0.3), 0u);
      EXPECT_EQ(close_thin_air(P, then, no_lattice, kept, 0), 0u);
    }
  }
}
