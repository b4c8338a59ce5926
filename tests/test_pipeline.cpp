// The frame loop on implicit solids: initial surfaces, rigid relabeling, ids, drift.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <unordered_map>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/locate/relabel.hpp"
#include "ddmesh/motion/rigid.hpp"
#include "ddmesh/run/frame_writers.hpp"
#include "ddmesh/sampling/sampling.hpp"
#include "ddmesh/scene/scene.hpp"

using namespace ddmesh;
using nlohmann::json;

namespace {

Scene scene_of(json objects, double spacing = 0.06, json motion = {{"type", "rigid"}}) {
  return parse_scene({{"name", "test"},
                      {"spacing", spacing},
                      {"domain_margin", 0.3},
                      {"objects", objects},
                      {"motion", motion}},
                     "test scene");
}

// The scene's simulation as `ddmesh run` steps it, relabeling with locator `name`.
Simulation simulation_of(const Scene& s, const std::string& name = "grid") {
  SimulationSettings settings;
  settings.threads = 2;
  settings.locator = name;
  return Simulation(s, "test scene", settings);
}

void expect_closed_surface(const Scene& s, int euler, double analytic_volume) {
  Simulation sim = simulation_of(s);
  const FrameMetrics m = sim.measure();
  ASSERT_EQ(m.materials.count(1), 1u);
  const MaterialStats& st = m.materials.at(1);
  EXPECT_TRUE(st.closed);
  EXPECT_EQ(st.components, 1);
  EXPECT_EQ(st.euler_characteristic, euler);
  EXPECT_NEAR(st.volume, analytic_volume, 0.05 * analytic_volume);
  EXPECT_GT(m.border_vertices, 0u);
}

// Cells whose label differs from labeling the frame directly against the solids.
double mislabeled_share(const Frame& f, const std::vector<SceneObject>& moved_objects) {
  const auto truth = label_from_solids(f.points.positions, f.mesh, moved_objects, 2);
  size_t differ = 0;
  for (size_t c = 0; c < truth.size(); ++c) differ += truth[c] != f.mesh.labels[c];
  return double(differ) / double(truth.size());
}

}  // namespace

TEST(InitialMesh, SphereIsClosedWithEulerCharacteristicTwo) {
  const double r = 0.6;
  expect_closed_surface(
      scene_of(json::array({{{"shape", "sphere"}, {"radius", r}, {"material", 1}}})), 2,
      4.0 / 3.0 * std::numbers::pi * r * r * r);
}

TEST(InitialMesh, CubeIsClosedWithEulerCharacteristicTwo) {
  expect_closed_surface(scene_of(json::array({{{"shape", "box"},
                                               {"size", {1, 1, 1}},
                                               {"material", 1},
                                               {"transform", {{"rotate_deg", {10, 20, 30}}}}}})),
                        2, 1.0);
}

TEST(InitialMesh, TorusIsClosedWithEulerCharacteristicZero) {
  const double R = 1.0, r = 0.35;
  expect_closed_surface(scene_of(json::array({{{"shape", "torus"},
                                               {"major_radius", R},
                                               {"minor_radius", r},
                                               {"material", 1},
                                               {"transform", {{"rotate_deg", {90, 0, 0}}}}}})),
                        0, 2 * std::numbers::pi * std::numbers::pi * R * r * r);
}

TEST(InitialMesh, CapsuleIsClosedWithEulerCharacteristicTwo) {
  const double L = 0.8, r = 0.3;
  expect_closed_surface(scene_of(json::array({{{"shape", "capsule"},
                                               {"length", L},
                                               {"radius", r},
                                               {"material", 1},
                                               {"transform", {{"rotate_deg", {30, 40, 0}}}}}})),
                        2, std::numbers::pi * r * r * L + 4.0 / 3.0 * std::numbers::pi * r * r * r);
}

TEST(InitialMesh, YIsOneClosedPieceWithEulerCharacteristicTwo) {
  const Scene s = scene_of(
      json::array({{{"shape", "y"}, {"arm_length", 0.8}, {"radius", 0.22}, {"material", 1}}}),
      0.05);
  // The reference volume is the solid's own numerical integral of its implicit function;
  // check it first against the three capsules it blends (their union minus the overlaps
  // at the center is a little less than their sum).
  const double v = s.objects[0].solid->volume();
  const double capsule =
      std::numbers::pi * 0.22 * 0.22 * 0.8 + 4.0 / 3.0 * std::numbers::pi * 0.22 * 0.22 * 0.22;
  EXPECT_GT(v, 2.0 * capsule);
  EXPECT_LT(v, 3.0 * capsule);
  expect_closed_surface(s, 2, v);
}

TEST(InitialMesh, LinkedToriAreTwoClosedTori) {
  const Scene s = scene_of(
      json::array(
          {{{"shape", "torus"}, {"major_radius", 0.7}, {"minor_radius", 0.2}, {"material", 1}},
           {{"shape", "torus"},
            {"major_radius", 0.7},
            {"minor_radius", 0.2},
            {"material", 2},
            {"transform", {{"translate", {0.7, 0, 0}}, {"rotate_deg", {90, 0, 0}}}}}}),
      0.045);
  Simulation sim = simulation_of(s);
  const FrameMetrics m = sim.measure();
  ASSERT_EQ(m.materials.size(), 2u);
  const double volume = 2 * std::numbers::pi * std::numbers::pi * 0.7 * 0.2 * 0.2;
  for (const auto& [mat, st] : m.materials) {
    EXPECT_TRUE(st.closed) << "material " << mat;
    EXPECT_EQ(st.components, 1) << "material " << mat;
    EXPECT_EQ(st.euler_characteristic, 0) << "material " << mat;
    EXPECT_NEAR(st.volume, volume, 0.03 * volume) << "material " << mat;
  }
}

TEST(Scene, TargetCellsSetsTheSpacing) {
  const json objects = json::array({{{"shape", "sphere"}, {"radius", 0.5}, {"material", 1}}});
  for (const char* air : {"uniform", "graded"}) {  // the estimate knows either lattice
    const Scene s =
        parse_scene({{"target_cells", 30000}, {"air", air}, {"objects", objects}}, "test");
    const Frame f = initial_frame(s, 2);
    EXPECT_GT(double(f.mesh.size()), 0.6 * 30000) << air << " spacing " << s.spacing;
    EXPECT_LT(double(f.mesh.size()), 1.6 * 30000) << air << " spacing " << s.spacing;
  }
  EXPECT_THROW(parse_scene({{"target_cells", 30000}, {"spacing", 0.1}, {"objects", objects}}, "t"),
               InputError);
  EXPECT_THROW(parse_scene({{"objects", objects}}, "t"), InputError);
}

// Every built-in scene, at its own settings, runs its first frames: its motion keeps within
// the step the relabel can follow (max_step), and its surfaces stay closed.
TEST(Scene, EveryBuiltinSceneRunsItsFirstFrames) {
  for (const auto& [name, text] : builtin_scenes()) {
    SCOPED_TRACE(name);
    Scene scene;
    std::optional<Simulation> sim;
    try {
      scene = load_scene(name);
      sim.emplace(scene, name, SimulationSettings{1});
    } catch (const InputError& e) {  // the scenes of CGAL's sample meshes (setup.sh --data)
      std::printf("%s skipped: %s\n", name.c_str(), e.what());
      continue;
    }
    for (int k = 1; k <= 3; ++k) {
      const FrameMetrics m = sim->step();
      for (const auto& [material, st] : m.materials) EXPECT_TRUE(st.closed) << "frame " << k;
    }
  }
}

TEST(InitialMesh, GearIsOneClosedPieceWithEulerCharacteristicZero) {
  const Scene s = scene_of(json::array({{{"shape", "gear"},
                                         {"teeth", 10},
                                         {"material", 1},
                                         {"transform", {{"rotate_deg", {20, 10, 0}}}}}}),
                           0.035);
  expect_closed_surface(s, 0, s.objects[0].solid->volume());
  // The outline's area is the shoelace area of its polygon: check the reference volume
  // against the annulus between the root and tip radii it must lie within.
  const double v = s.objects[0].solid->volume(), pi = std::numbers::pi;
  EXPECT_GT(v, (pi * 0.8 * 0.8 - pi * 0.25 * 0.25) * 0.3);
  EXPECT_LT(v, (pi * 1.0 * 1.0 - pi * 0.25 * 0.25) * 0.3);
}

namespace {

// Distance from q to the triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
double point_triangle_distance(Vec3 q, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = q - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm(q - a);
  const Vec3 bp = q - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm(q - b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm(q - (a + (d1 / (d1 - d3)) * ab));
  const Vec3 cp = q - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm(q - c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm(q - (a + (d2 / (d2 - d6)) * ac));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return norm(q - (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)));
  const double denom = 1 / (va + vb + vc);
  return norm(q - (a + (vb * denom) * ab + (vc * denom) * ac));
}

// The two sides of the Hausdorff distance between the material-1 surface of frame 0 and
// the solid: from the surface (its vertices and face centroids) to the solid, and from
// `samples` points of the solid's surface to the surface's triangles.
struct SurfaceDistances {
  double to_solid = 0, from_solid = 0;
};

SurfaceDistances surface_distances(const Scene& s, int samples) {
  Simulation sim = simulation_of(s);
  sim.measure();
  const Solid& solid = *s.objects[0].solid;
  const auto& P = sim.frame().points.positions;
  const MaterialSurface& m = sim.surfaces().at(0);
  SurfaceDistances d;
  for (uint32_t v : m.vertices)
    d.to_solid = std::max(d.to_solid, std::fabs(solid.signed_distance(P[v])));
  for (const auto& f : m.faces) {
    const Vec3 c = (P[m.vertices[f[0]]] + P[m.vertices[f[1]]] + P[m.vertices[f[2]]]) / 3.0;
    d.to_solid = std::max(d.to_solid, std::fabs(solid.signed_distance(c)));
  }
  Rng rng(99);
  for (int i = 0; i < samples; ++i) {
    const Vec3 q = solid.sample_surface(rng).position;
    double nearest = INFINITY;
    for (const auto& f : m.faces)
      nearest =
          std::min(nearest, point_triangle_distance(q, P[m.vertices[f[0]]], P[m.vertices[f[1]]],
                                                    P[m.vertices[f[2]]]));
    d.from_solid = std::max(d.from_solid, nearest);
  }
  return d;
}

}  // namespace

TEST(InitialMesh, SmoothSurfacesStayWithinOneSpacingOfTheSolid) {
  const double h = 0.06;
  for (const json& object :
       {json{{"shape", "sphere"}, {"radius", 0.6}, {"material", 1}},
        json{{"shape", "torus"}, {"major_radius", 0.8}, {"minor_radius", 0.3}, {"material", 1}},
        json{{"shape", "capsule"}, {"length", 0.8}, {"radius", 0.3}, {"material", 1}}}) {
    const SurfaceDistances d = surface_distances(scene_of(json::array({object}), h), 2000);
    EXPECT_LT(d.to_solid, 1.0 * h) << object.dump();  // the bound; measured 0.07-0.12 h
    EXPECT_LT(d.from_solid, 1.0 * h) << object.dump();
    // Delaunay refinement bounds the distance of its facets' surface centers by h / 10.
    json refined = object;
    refined["sampling"] = "delaunay_refinement";
    const SurfaceDistances r = surface_distances(scene_of(json::array({refined}), h), 2000);
    EXPECT_LT(r.to_solid, 0.15 * h) << refined.dump();  // measured 0.05-0.10 h
    EXPECT_LT(r.from_solid, 0.15 * h) << refined.dump();
  }
}

TEST(InitialMesh, BoxCornersAndEdgesAreKept) {
  const double h = 0.06;
  const Scene s = scene_of(json::array({{{"shape", "box"},
                                         {"size", {1, 0.8, 0.6}},
                                         {"material", 1},
                                         {"transform", {{"rotate_deg", {10, 20, 30}}}}}}),
                           h);
  Simulation sim = simulation_of(s);
  sim.measure();
  const auto& P = sim.frame().points.positions;
  const MaterialSurface& m = sim.surfaces().at(0);
  const Transform t{{}, {10, 20, 30}, 1.0};
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner = t.apply({k & 1 ? 0.5 : -0.5, k & 2 ? 0.4 : -0.4, k & 4 ? 0.3 : -0.3});
    double nearest = INFINITY;
    for (uint32_t v : m.vertices) nearest = std::min(nearest, norm(P[v] - corner));
    EXPECT_LT(nearest, 0.5 * h) << "corner " << k;
  }
  // Every point along an edge is within 0.5 h of a surface vertex.
  const Vec3 a = t.apply({-0.5, -0.4, -0.3}), b = t.apply({0.5, -0.4, -0.3});
  for (int i = 0; i <= 50; ++i) {
    const Vec3 q = a + (i / 50.0) * (b - a);
    double nearest = INFINITY;
    for (uint32_t v : m.vertices) nearest = std::min(nearest, norm(P[v] - q));
    EXPECT_LT(nearest, 0.5 * h) << "edge point " << i;
  }
  EXPECT_LT(surface_distances(s, 500).to_solid, 0.5 * h);
}

TEST(InitialMesh, AnInteriorLatticeFillsTheObjectAndMovesWithIt) {
  const double r = 0.6;
  Scene s = scene_of(json::array({{{"shape", "sphere"}, {"radius", r}, {"material", 1}}}), 0.06,
                     {{"type", "rigid"}, {"translate_per_frame", {0.03, 0, 0}}});
  s.interior_lattice = true;
  const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  expect_closed_surface(s, 2, volume);
  Simulation sim = simulation_of(s);
  EXPECT_GT(sim.measure().floaters, 20u);  // interior points: every cell around them is material
  // The object's points deep inside (the interior lattice) before the step...
  std::map<uint64_t, Vec3> deep;
  for (size_t v = 0; v < sim.frame().points.size(); ++v)
    if (sim.frame().points.object[v] == 0 && norm(sim.frame().points.positions[v]) < r - 0.1)
      deep[sim.frame().points.ids[v]] = sim.frame().points.positions[v];
  EXPECT_GT(deep.size(), 30u);
  const FrameMetrics m = sim.step();
  EXPECT_TRUE(m.materials.at(1).closed);
  EXPECT_NEAR(m.materials.at(1).volume, volume, 0.05 * volume);
  // ...moved with the sphere.
  const Frame& f = sim.frame();
  size_t moved = 0;
  for (size_t v = 0; v < f.points.size(); ++v)
    if (const auto it = deep.find(f.points.ids[v]); it != deep.end()) {
      EXPECT_LT(norm(f.points.positions[v] - (it->second + Vec3{0.03, 0, 0})), 1e-12);
      ++moved;
    }
  EXPECT_EQ(moved, deep.size());
}

TEST(InitialMesh, SeveralMaterialsEachGetTheirSurface) {
  const Scene s = scene_of(json::array({{{"shape", "sphere"}, {"radius", 0.4}, {"material", 1}},
                                        {{"shape", "box"},
                                         {"size", {0.6, 0.6, 0.6}},
                                         {"material", 2},
                                         {"transform", {{"translate", {1.2, 0, 0}}}}}}));
  Simulation sim = simulation_of(s);
  const FrameMetrics m = sim.measure();
  ASSERT_EQ(m.materials.size(), 2u);
  for (const auto& [mat, st] : m.materials) {
    EXPECT_TRUE(st.closed) << "material " << mat;
    EXPECT_EQ(st.euler_characteristic, 2) << "material " << mat;
  }
}

TEST(Relabel, RigidMotionKeepsLabelsAndVolumes) {
  // A torus rotating 4 degrees a frame about z around a moving center, and translating.
  const Vec3 t{0.02, 0.01, 0};
  const Vec3 center{0.1, 0, 0};
  const double step_deg = 4;
  const Scene s = scene_of(json::array({{{"shape", "torus"},
                                         {"major_radius", 0.8},
                                         {"minor_radius", 0.3},
                                         {"material", 1},
                                         {"transform", {{"rotate_deg", {60, 0, 0}}}}}}),
                           0.06,
                           {{"type", "rigid"},
                            {"rotate_deg_per_frame", {0, 0, step_deg}},
                            {"translate_per_frame", {t.x, t.y, t.z}},
                            {"center", {center.x, center.y, center.z}}});
  Simulation sim = simulation_of(s);
  double volume = sim.measure().materials.at(1).volume;
  for (int k = 1; k <= 4; ++k) {
    const FrameMetrics m = sim.step();
    // After k frames p = R^k (p0 - center) + center + k t, R^k about z: the torus with
    // rotation Rz(k step) Rx(60) (Transform's order) and translation center + k t - R^k center.
    const Transform rk{{}, {0, 0, k * step_deg}, 1.0};
    const Vec3 shift = center + double(k) * t - rk.rotate(center);
    std::vector<SceneObject> moved;
    moved.push_back({make_torus(0.8, 0.3, Transform{shift, {60, 0, k * step_deg}, 1.0}), 1});
    EXPECT_LE(mislabeled_share(sim.frame(), moved), 0.005) << "frame " << k;
    const double v = m.materials.at(1).volume;
    EXPECT_LT(std::fabs(v - volume) / volume, 0.005) << "frame " << k;
    EXPECT_TRUE(m.materials.at(1).closed);
    volume = v;
  }
}

TEST(Relabel, IdentityDriftIsSmallAndReported) {
  const Scene s = scene_of(json::array(
      {{{"shape", "torus"}, {"major_radius", 0.8}, {"minor_radius", 0.3}, {"material", 1}}}));
  Simulation sim = simulation_of(s);
  const double drift = sim.identity_drift();
  // Recounted here: the share of cells whose circumcenter lies in a cell of another label, or
  // outside the mesh while the cell is not air, found by another locator. Near the surface
  // some circumcenters leave their cell's material, so the drift is not 0.
  const Frame& f = sim.frame();
  auto walk = make_locator("walk");
  walk->build(f.points.positions, f.mesh, 2);
  LocateCounters counters;
  size_t differ = 0;
  for (size_t c = 0; c < f.mesh.size(); ++c) {
    const auto& v = f.mesh.cells[c];
    const auto& P = f.points.positions;
    const int32_t in =
        walk->locate(circumcenter({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}), -1, counters);
    differ += (in < 0 ? kAir : f.mesh.labels[in]) != f.mesh.labels[c];
  }
  EXPECT_EQ(drift, double(differ) / double(f.mesh.size()));
  EXPECT_GT(drift, 0.0);
  EXPECT_LT(drift, 0.01);
  FrameMetrics m = sim.measure();
  EXPECT_FALSE(m.to_json().contains("identity_drift"));  // reported only where measured
  m.identity_drift = drift;
  EXPECT_EQ(m.to_json().at("identity_drift").get<double>(), drift);
}

TEST(Relabel, EveryLocatorRunsTheSameFrames) {
  const Scene s = scene_of(json::array({{{"shape", "sphere"}, {"radius", 0.5}, {"material", 1}}}),
                           0.1, {{"type", "jitter"}, {"jitter", 0.2}});
  Simulation brute = simulation_of(s, "brute");
  std::vector<Simulation> others;
  for (const char* name : {"cgal", "grid", "grid+", "walk", "walk-lagrange", "region"})
    others.push_back(simulation_of(s, name));
  for (int k = 1; k <= 3; ++k) {
    brute.step();
    for (auto& sim : others) {
      sim.step();
      ASSERT_EQ(sim.frame().mesh.labels, brute.frame().mesh.labels) << "frame " << k;
    }
  }
}

namespace {

// Translates every point, lattice included, by `shift` and churns ids: a point whose id is a
// multiple of 5 is removed and replaced by a new point where it was (born at its old position), and
// for each point whose id is a multiple of 11 a new point is born deep inside the sphere.
class ChurnMotion final : public Motion {
 public:
  explicit ChurnMotion(Vec3 shift) : shift_(shift) {}
  MovedPoints advance(const MotionInput& input) override {
    MovedPoints out;
    const PointSet& in = input.frame.points;
    auto add = [&](Vec3 previous, Vec3 d, uint64_t id, size_t v) {
      out.points.push_back(previous + d, id, in.object[v], in.flags[v]);
      out.previous.push_back(previous);
    };
    for (size_t v = 0; v < in.size(); ++v) {
      const Vec3 p = in.positions[v];
      if (in.flags[v] & kLatticePoint) {
        add(p, shift_, in.ids[v], v);
        continue;
      }
      add(p, shift_, in.ids[v] % 5 == 0 ? kNewId : in.ids[v], v);
      if (in.ids[v] % 11 == 0) add(center_ + 0.6 * (p - center_), shift_, kNewId, v);
    }
    center_ += shift_;
    return out;
  }

 private:
  Vec3 shift_, center_;
};

}  // namespace

TEST(Motion, AddingAndRemovingPointsKeepsIdsUniqueAndPreviousPositionsRight) {
  const Scene s =
      scene_of(json::array({{{"shape", "sphere"}, {"radius", 0.5}, {"material", 1}}}), 0.08);
  const Vec3 shift{0.1, 0.0, 0.0};
  Simulation sim(initial_frame(s, 2), std::make_unique<ChurnMotion>(shift), make_locator("grid"),
                 2);
  std::set<uint64_t> ever;
  for (uint64_t id : sim.frame().points.ids) ever.insert(id);
  for (int k = 1; k <= 3; ++k) {
    std::unordered_map<uint64_t, Vec3> before;
    const Frame& f0 = sim.frame();
    for (size_t v = 0; v < f0.points.size(); ++v) before[f0.points.ids[v]] = f0.points.positions[v];
    sim.step();
    const Frame& f = sim.frame();
    std::set<uint64_t> now(f.points.ids.begin(), f.points.ids.end());
    EXPECT_EQ(now.size(), f.points.size()) << "ids are not unique";
    size_t fresh = 0;
    for (size_t v = 0; v < f.points.size(); ++v) {
      const uint64_t id = f.points.ids[v];
      const auto it = before.find(id);
      if (it == before.end()) {
        EXPECT_EQ(ever.count(id), 0u) << "an id came back";
        ++fresh;
      } else {
        EXPECT_EQ(f.points.positions[v], it->second + shift);
      }
      ever.insert(id);
    }
    EXPECT_GT(fresh, 0u);
    // Relabeling followed the translation: the labels match the moved sphere.
    std::vector<SceneObject> moved;
    moved.push_back({make_sphere(0.5, Transform{double(k) * shift, {}, 1.0}), 1});
    EXPECT_LE(mislabeled_share(f, moved), 0.005) << "frame " << k;
  }
}

TEST(Motion, JitterKeepsEveryIdAndIsSeeded) {
  const Scene s = scene_of(json::array({{{"shape", "sphere"}, {"radius", 0.5}, {"material", 1}}}),
                           0.1, {{"type", "jitter"}, {"jitter", 0.3}});
  // The motion alone: without resampling, which adds and drops points.
  auto motion_only = [&] {
    return Simulation(initial_frame(s, 2), make_motion(s, "test scene"), make_locator("grid"), 2);
  };
  Simulation a = motion_only(), b = motion_only();
  const auto ids0 = a.frame().points.ids;
  const auto p0 = a.frame().points.positions;
  a.step();
  b.step();
  EXPECT_EQ(a.frame().points.ids, ids0);
  EXPECT_EQ(a.frame().mesh.labels, b.frame().mesh.labels);
  EXPECT_TRUE(a.frame().points.positions == b.frame().points.positions);
  EXPECT_FALSE(a.frame().points.positions == p0);
}

TEST(Cutaway, TheHalfBehindThePlaneIsClosedAndShowsItsTetrahedraOnTheCut) {
  const Scene s = scene_of(json::array({{{"shape", "sphere"}, {"radius", 0.6}, {"material", 1}}}));
  Simulation sim = simulation_of(s);
  const FrameMetrics m = sim.measure();
  const Cutaway view = cutaway_mesh(s, sim.frame(), Vec3{0, 0, 0}, Vec3{1, 0, 0});
  ASSERT_EQ(view.cut.size(), view.mesh.faces.size());
  size_t cut = 0;
  for (uint8_t c : view.cut) cut += c;
  const size_t surface = view.cut.size() - cut;
  EXPECT_GT(cut, 10u);
  // About half of the sphere's surface faces are behind the plane.
  const double half = double(surface) / double(m.materials.at(1).faces);
  EXPECT_GT(half, 0.35);
  EXPECT_LT(half, 0.65);
  // The boundary of a union of cells is closed: every edge is on an even number of its faces.
  std::map<std::array<double, 3>, int> vertex_of;
  auto id = [&](Vec3 p) {
    return vertex_of.emplace(std::array{p.x, p.y, p.z}, vertex_of.size()).first->second;
  };
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : view.mesh.faces)
    for (int i = 0; i < 3; ++i) {
      const int a = id(view.mesh.vertices[f[i]]), b = id(view.mesh.vertices[f[(i + 1) % 3]]);
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [e, n] : edges) ASSERT_EQ(n % 2, 0) << "edge " << e.first << "-" << e.second;
  for (Label l : view.mesh.materials) EXPECT_EQ(l, 1);
}
