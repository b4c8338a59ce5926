// Invariants of the frames the loop makes: neighbors reciprocal across the same face, -1 on the
// convex hull only, cells positively oriented; and a checkpoint that gives back its frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "ddmesh/core/geometry.hpp"
#include "ddmesh/core/random.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/io/checkpoint.hpp"
#include "ddmesh/remesh/delaunay.hpp"
#include "ddmesh/sampling/sampling.hpp"
#include "ddmesh/scene/scene.hpp"
#include "exact_oracle.hpp"

using namespace ddmesh;

namespace {

// A weathering box beside a sphere: the motion moves surface points, the resampler inserts and
// merges points and maintains the air lattice, as in `ddmesh run`.
Scene weathering_scene(const std::string& air = "graded") {
  return parse_scene(nlohmann::json::parse(R"({
    "name": "frames", "spacing": 0.09, "domain_margin": 0.3, "seed": 5, "air": ")" +
                                           air + R"(",
    "objects": [{"shape": "box", "size": [1, 1, 1], "material": 1},
                {"shape": "sphere", "radius": 0.3, "material": 2,
                 "transform": {"translate": [1.0, 0, 0]}}],
    "motion": {"type": "weathering", "mode": "normalize", "rate": 0.3,
               "durability": {"type": "noise", "scale": 0.4}}})"),
                     "test scene");
}

SimulationSettings settings() {
  SimulationSettings s;
  s.threads = 2;
  return s;
}

// The scene's simulation as `ddmesh run` steps it.
Simulation simulation_of(const Scene& s) { return Simulation(s, "test scene", settings()); }

std::array<Vec3, 4> corners(const std::vector<Vec3>& P, const std::array<uint32_t, 4>& v) {
  return {P[v[0]], P[v[1]], P[v[2]], P[v[3]]};
}

// The vertices of cell c's face opposite vertex i, in kOutwardFace's order (normal outwards).
std::array<Vec3, 3> outward_face(const std::vector<Vec3>& P, const TetMesh& m, size_t c, int i) {
  const auto& f = kOutwardFace[i];
  return {P[m.cells[c][f[0]]], P[m.cells[c][f[1]]], P[m.cells[c][f[2]]]};
}

// Checks that every cell is positively oriented (exactly); that a face shared by two cells is
// the face across which each names the other, the other cell lying in front of it; and that a
// face of one cell only has neighbor -1 and every point of the frame behind it (on the hull).
void expect_consistent_neighbors(const std::vector<Vec3>& P, const TetMesh& m) {
  ASSERT_EQ(m.neighbors.size(), m.cells.size());
  // Each face (its sorted vertices) with the cells and local indices it belongs to.
  std::map<std::array<uint32_t, 3>, std::vector<std::pair<size_t, int>>> faces;
  for (size_t c = 0; c < m.size(); ++c) {
    const auto t = corners(P, m.cells[c]);
    ASSERT_GT(exact_oracle::orientation(t[0], t[1], t[2], t[3]), 0) << "cell " << c;
    for (int i = 0; i < 4; ++i) {
      std::array<uint32_t, 3> key;
      for (int j = 0, k = 0; j < 4; ++j)
        if (j != i) key[k++] = m.cells[c][j];
      std::sort(key.begin(), key.end());
      faces[key].push_back({c, i});
    }
  }
  size_t shared = 0, hull = 0;
  for (const auto& [key, cells] : faces) {
    ASSERT_LE(cells.size(), 2u) << "a face of more than two cells";
    const auto [c, i] = cells[0];
    const auto f = outward_face(P, m, c, i);
    if (cells.size() == 2) {
      const auto [n, k] = cells[1];
      EXPECT_EQ(m.neighbors[c][i], int32_t(n)) << "cell " << c << " face " << i;
      EXPECT_EQ(m.neighbors[n][k], int32_t(c)) << "cell " << n << " face " << k;
      EXPECT_GT(exact_oracle::orientation(f[0], f[1], f[2], P[m.cells[n][k]]), 0)
          << "cells " << c << " and " << n << " lie on the same side of their face";
      ++shared;
      continue;
    }
    EXPECT_EQ(m.neighbors[c][i], -1) << "cell " << c << " face " << i;
    for (size_t v = 0; v < P.size(); ++v)
      ASSERT_LE(orientation(f[0], f[1], f[2], P[v]), 0)
          << "the face " << i << " of cell " << c << " has neighbor -1 but point " << v
          << " in front of it: it is not on the convex hull";
    ++hull;
  }
  EXPECT_GT(shared, hull);
  EXPECT_GT(hull, 0u);
}

void expect_same_points(const PointSet& a, const PointSet& b) {
  EXPECT_TRUE(a.positions == b.positions);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.object, b.object);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.durability, b.durability);
}

}  // namespace

TEST(Frames, NeighborsAreReciprocalAndMinusOneOnlyOnTheHull) {
  // The triangulation itself, with and without CGAL's triangulation kept...
  Rng rng(3);
  std::vector<Vec3> points;
  for (int i = 0; i < 3000; ++i)
    points.push_back({rng.uniform(0, 1), rng.uniform(0, 1), rng.uniform(0, 1)});
  for (const bool keep : {false, true}) {
    const auto tet = delaunay_tetrahedralize(points, keep);
    ASSERT_EQ(tet.kept.size(), points.size());
    expect_consistent_neighbors(points, tet.mesh);
  }
  if (HasFailure()) return;  // the frame loop walks the neighbors: it would not get far
  // ...and the frames of a run.
  const Scene s = weathering_scene();
  Simulation sim = simulation_of(s);
  expect_consistent_neighbors(sim.frame().points.positions, sim.frame().mesh);
  for (int k = 1; k <= 2; ++k) {
    sim.step();
    expect_consistent_neighbors(sim.frame().points.positions, sim.frame().mesh);
  }
}

TEST(Checkpoint, EncodingGivesBackEveryField) {
  const Scene s = weathering_scene("uniform");  // whose checkpoint holds frame 0's lattice
  Simulation sim = simulation_of(s);
  sim.step();
  sim.step();
  Checkpoint c = sim.checkpoint(scene_fingerprint(s.source.dump()), {0.5, 1.25, 2, 3, 4, 5, 6, 7});
  c.motion_state = std::string("a motion's\0state", 16);  // the built-in motions keep none
  ASSERT_FALSE(c.lattice_home.empty());
  ASSERT_NE(c.previous, c.points.positions);
  const std::string bytes = encode_checkpoint(c);
  const Checkpoint d = decode_checkpoint(bytes, "test checkpoint");
  EXPECT_EQ(d.scene_hash, c.scene_hash);
  EXPECT_EQ(d.frame, 2);
  EXPECT_EQ(d.next_id, c.next_id);
  expect_same_points(d.points, c.points);
  EXPECT_TRUE(d.previous == c.previous);
  EXPECT_EQ(d.labels, c.labels);
  EXPECT_EQ(d.cells_hash, cells_hash(sim.frame().mesh));
  EXPECT_TRUE(d.lattice_home == c.lattice_home);
  EXPECT_EQ(d.totals, c.totals);
  EXPECT_EQ(d.motion_state, c.motion_state);
  EXPECT_EQ(encode_checkpoint(d), bytes);
}

TEST(Checkpoint, AResumedSimulationStepsToTheSameFrames) {
  const Scene s = weathering_scene();
  Simulation sim = simulation_of(s);
  sim.step();
  sim.step();
  const std::string bytes =
      encode_checkpoint(sim.checkpoint(scene_fingerprint(s.source.dump()), {}));
  Simulation resumed = Simulation::resume(
      s, "test scene", settings(), decode_checkpoint(bytes, "test checkpoint"), "test checkpoint");
  EXPECT_EQ(resumed.index(), 2);
  expect_same_points(resumed.frame().points, sim.frame().points);
  EXPECT_EQ(resumed.frame().mesh.cells, sim.frame().mesh.cells);
  EXPECT_EQ(resumed.frame().mesh.labels, sim.frame().mesh.labels);
  EXPECT_TRUE(resumed.previous_positions() == sim.previous_positions());
  for (int k = 3; k <= 4; ++k) {
    const FrameMetrics a = sim.step(), b = resumed.step();
    EXPECT_EQ(b.frame, k);
    const Frame &fa = sim.frame(), &fb = resumed.frame();
    expect_same_points(fb.points, fa.points);
    EXPECT_EQ(fb.mesh.cells, fa.mesh.cells) << "frame " << k;
    EXPECT_EQ(fb.mesh.neighbors, fa.mesh.neighbors) << "frame " << k;
    EXPECT_EQ(fb.mesh.labels, fa.mesh.labels) << "frame " << k;
    EXPECT_TRUE(resumed.previous_positions() == sim.previous_positions()) << "frame " << k;
    // The metrics, timings and memory aside, are the same.
    auto ja = a.to_json(), jb = b.to_json();
    for (auto* j : {&ja, &jb}) {
      j->erase("timings_s");
      j->erase("remesh_parts_s");
      j->erase("resident_bytes");
    }
    EXPECT_EQ(jb, ja) << "frame " << k;
    EXPECT_GT(a.resample.inserted + a.resample.merged + a.resample.lattice_removed, 0u);
  }
}
