// Remeshing: canonical cell arrays (whatever the insertion order or thread count), the
// parallel rebuild, and the local update against a full rebuild.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "ddmesh/core/error.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/locate/relabel.hpp"
#include "ddmesh/remesh/canonical.hpp"
#include "ddmesh/remesh/delaunay.hpp"
#include "ddmesh/remesh/face_table.hpp"
#include "ddmesh/remesh/local_update.hpp"
#include "ddmesh/remesh/splice.hpp"
#include "ddmesh/scene/scene.hpp"

using namespace ddmesh;

namespace {

// An exact lattice (many cospherical points) with random points among its nodes.
std::vector<Vec3> lattice_and_random(int side, int random, uint32_t seed) {
  std::vector<Vec3> p;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) p.push_back({0.1 * i, 0.1 * j, 0.1 * k});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.1 * (side - 1) - 0.05);
  for (int i = 0; i < random; ++i) p.push_back({u(rng), u(rng), u(rng)});
  return p;
}

void expect_same_mesh(const Tetrahedralization& a, const Tetrahedralization& b) {
  EXPECT_EQ(a.kept, b.kept);
  ASSERT_EQ(a.mesh.size(), b.mesh.size());
  EXPECT_TRUE(a.mesh.cells == b.mesh.cells);
  EXPECT_TRUE(a.mesh.neighbors == b.mesh.neighbors);
}

}  // namespace

TEST(Canonical, SameArraysWhateverTheInsertionOrder) {
  const std::vector<Vec3> p = lattice_and_random(9, 1500, 7);
  const Tetrahedralization direct = delaunay_tetrahedralize(p);
  ASSERT_EQ(direct.kept.size(), p.size());
  std::vector<uint32_t> perm(p.size());
  std::iota(perm.begin(), perm.end(), 0u);
  std::mt19937 rng(3);
  for (int round = 0; round < 3; ++round) {
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Vec3> shuffled;
    for (uint32_t i : perm) shuffled.push_back(p[i]);
    Tetrahedralization t = delaunay_tetrahedralize(shuffled);
    ASSERT_EQ(t.kept.size(), p.size());
    for (auto& c : t.mesh.cells)
      for (uint32_t& v : c) v = perm[t.kept[v]];  // back to the original indices
    canonicalize(t.mesh, p.size());
    t.kept = direct.kept;
    expect_same_mesh(t, direct);
  }
}

namespace {

// Grows a triangulation batch by batch with GrowingDelaunay::update: the cells must be those of
// all the points inserted at once, and the slots not listed as placed must keep their cells.
void expect_updates_give_one_insertion(const std::vector<Vec3>& points,
                                       const std::vector<size_t>& batch_ends,
                                       size_t* shrinking_batches) {
  GrowingDelaunay grown;
  TetMesh mesh;
  ASSERT_TRUE(grown.insert({points.begin(), points.begin() + batch_ends[0]}, 0));
  grown.cells(mesh);
  for (size_t b = 1; b < batch_ends.size(); ++b) {
    const TetMesh before = mesh;
    std::vector<int32_t> placed;
    ASSERT_TRUE(grown.update({points.begin(), points.begin() + batch_ends[b]}, batch_ends[b - 1],
                             mesh, placed));
    *shrinking_batches += mesh.size() < before.size();
    std::vector<uint8_t> is_placed(mesh.size(), 0);
    for (int32_t c : placed) is_placed.at(c) = 1;
    for (size_t c = 0; c < std::min(mesh.size(), before.size()); ++c)
      if (!is_placed[c]) ASSERT_EQ(mesh.cells[c], before.cells[c]) << "slot " << c;
  }
  GrowingDelaunay whole;
  TetMesh expected;
  ASSERT_TRUE(whole.insert(points, 0));
  whole.cells(expected);
  canonicalize(mesh, points.size());
  canonicalize(expected, points.size());
  ASSERT_EQ(mesh.size(), expected.size());
  EXPECT_TRUE(mesh.cells == expected.cells);
  EXPECT_TRUE(mesh.neighbors == expected.neighbors);
}

}  // namespace

TEST(GrowingDelaunay, UpdatesInPlaceGiveTheCellsOfOneInsertion) {
  size_t shrinking = 0;
  // Lattice points with random ones, then batches of random points.
  const std::vector<Vec3> p = lattice_and_random(6, 400, 11);
  expect_updates_give_one_insertion(p, {216, 220, 260, 261, 400, p.size()}, &shrinking);
  // Points near a sphere and the corners of a cube around it, then the sphere's center: it
  // conflicts with the sphere's cells, and the fan of their outer faces around it has fewer
  // cells, so slots are freed among those of the cells that stay.
  std::vector<Vec3> s;
  for (int c = 0; c < 8; ++c)
    s.push_back({c & 1 ? 3.0 : -3.0, c & 2 ? 3.0 : -3.0, c & 4 ? 3.0 : -3.0});
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const Vec3 d{n(rng), n(rng), n(rng)};
    s.push_back((1.0 / norm(d)) * d);
  }
  s.push_back({0, 0, 0});
  expect_updates_give_one_insertion(s, {308, 309}, &shrinking);
  EXPECT_GT(shrinking, 0u) << "no batch freed slots: the moving down is not tested";
}

TEST(Canonical, CellsRotatedAndSorted) {
  const Tetrahedralization t = delaunay_tetrahedralize(lattice_and_random(6, 300, 1));
  for (size_t c = 0; c < t.mesh.size(); ++c) {
    const auto& v = t.mesh.cells[c];
    EXPECT_LT(v[0], v[1]);
    EXPECT_LT(v[1], std::min(v[2], v[3]));
    if (c > 0) {
      const auto& u = t.mesh.cells[c - 1];
      EXPECT_LT(std::make_tuple(u[0], u[1], std::min(u[2], u[3]), std::max(u[2], u[3])),
                std::make_tuple(v[0], v[1], std::min(v[2], v[3]), std::max(v[2], v[3])));
    }
    for (int i = 0; i < 4; ++i) {  // neighbors opposite vertex i share the other three
      const int32_t n = t.mesh.neighbors[c][i];
      if (n < 0) continue;
      int shared = 0;
      for (int j = 0; j < 4; ++j)
        if (j != i) shared += std::count(t.mesh.cells[n].begin(), t.mesh.cells[n].end(), v[j]);
      EXPECT_EQ(shared, 3);
    }
  }
}

TEST(Canonical, ParallelRebuildGivesTheSerialArraysAndKeepsTheLowestDuplicate) {
  std::vector<Vec3> p = lattice_and_random(12, 4000, 11);
  std::mt19937 rng(5);
  // Copies of points put at random places, some before their original.
  for (int i = 0; i < 300; ++i) {
    const size_t from = rng() % p.size(), to = rng() % p.size();
    p.insert(p.begin() + to, p[from]);
  }
  const Tetrahedralization serial = delaunay_tetrahedralize(p);
  ASSERT_LT(serial.kept.size(), p.size());
  // The kept point of each position is its first occurrence.
  for (uint32_t k : serial.kept)
    for (uint32_t i = 0; i < k; ++i)
      ASSERT_FALSE(p[i].x == p[k].x && p[i].y == p[k].y && p[i].z == p[k].z) << k;
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    expect_same_mesh(delaunay_tetrahedralize_parallel(p, threads), serial);
    expect_same_mesh(delaunay_tetrahedralize(p, true), serial);
  }
}

namespace {

// The local update of `old` (the tetrahedralization of old_positions) to `positions`, compared
// with a full rebuild. Returns whether the update succeeded (it may give up, never differ).
bool expect_update_is_rebuild(const std::vector<Vec3>& old_positions, const TetMesh& old,
                              const std::vector<Vec3>& positions,
                              const std::vector<int32_t>& old_index, double max_share = 1.0) {
  auto locator = make_locator("region");
  locator->build(old_positions, old, 2);
  LocalUpdateStats stats;
  const auto local = local_delaunay_update(old_positions, old, positions, old_index,
                                           cell_finder(*locator), max_share, stats);
  if (!local) {
    EXPECT_FALSE(stats.fallback.empty());
    std::printf("the local update gave up: %s\n", stats.fallback.c_str());
    return false;
  }
  expect_same_mesh(*local, delaunay_tetrahedralize(positions));
  return true;
}

// Every face of a mesh is found, on a side that has it, and a face no cell has is not; after
// cells are replaced, their new faces are found and a face only the dead cells had is stale.
TEST(FaceTable, FindsEveryFaceOnASideThatHasItAndNoStaleOne) {
  Tetrahedralization t = delaunay_tetrahedralize(lattice_and_random(5, 60, 11));
  TetMesh& mesh = t.mesh;
  const auto identity = [](uint32_t v) { return v; };
  FaceTable table;
  table.build(mesh);
  const auto has = [&](int32_t side, const Triple& f) {
    return side >= 0 && face_of(mesh.cells[side / 4], side % 4, identity).v == f;
  };
  for (size_t c = 0; c < mesh.size(); ++c)
    for (int j = 0; j < 4; ++j) {
      const Triple f = face_of(mesh.cells[c], j, identity).v;
      EXPECT_TRUE(has(table.find(f), f)) << "cell " << c << " face " << j;
    }
  EXPECT_EQ(table.find({0, 1, 1000}), -1);
  // Cell 0 becomes a cell of new vertices (the table does not check geometry): its old faces
  // that no other cell has are stale, its new ones found.
  const std::array<uint32_t, 4> old = mesh.cells[0];
  mesh.cells[0] = {2000, 2001, 2002, 2003};
  table.update({0});
  for (int j = 0; j < 4; ++j) {
    const Triple gone = face_of(old, j, identity).v;
    const int32_t n = mesh.neighbors[0][j];
    if (n < 0) EXPECT_EQ(table.find(gone), -1) << "hull face " << j;
    const Triple made = face_of(mesh.cells[0], j, identity).v;
    EXPECT_EQ(table.find(made), 4 * 0 + j);
  }
}

// The splice of a cavity re-triangulated as it was gives back the old mesh, whichever cells are
// dead and on any thread count; with the old mesh out of canonical order, the canonical one.
TEST(Splice, ACavityFilledWithItsOwnCellsGivesTheOldMesh) {
  const Tetrahedralization t = delaunay_tetrahedralize(lattice_and_random(6, 200, 5));
  const size_t points = t.kept.size();
  const std::vector<int32_t> same_points = [&] {
    std::vector<int32_t> index(points);
    std::iota(index.begin(), index.end(), 0);
    return index;
  }();
  for (int every : {2, 7, 1000000})
    for (bool shuffled : {false, true})
      for (int threads : {1, 2}) {
        TetMesh old = t.mesh;
        if (shuffled) {  // cells in reverse order: the old mesh is not canonical
          std::reverse(old.cells.begin(), old.cells.end());
          std::reverse(old.neighbors.begin(), old.neighbors.end());
          const int32_t last = int32_t(old.size()) - 1;
          for (auto& n : old.neighbors)
            for (int32_t& u : n) u = u < 0 ? u : last - u;
        }
        std::vector<uint8_t> dead(old.size(), 0);
        std::vector<int32_t> dead_list, cavity_of(old.size(), -1);
        for (size_t c = 0; c < old.size(); c += every) {
          dead[c] = 1;
          cavity_of[c] = int32_t(dead_list.size());
          dead_list.push_back(int32_t(c));
        }
        CavityCells cavity;
        std::vector<CavityLink> links;
        for (int32_t d : dead_list) {
          cavity.cells.push_back(old.cells[d]);
          std::array<int32_t, 4> refs;
          for (int j = 0; j < 4; ++j) {
            const int32_t u = old.neighbors[d][j];
            refs[j] = u < 0 ? -1 : dead[u] ? -2 - cavity_of[u] : u;
            if (u >= 0 && !dead[u])
              links.push_back({u, int8_t(old.face_towards(u, d)), cavity_of[d]});
          }
          cavity.refs.push_back(refs);
        }
        const Tetrahedralization out =
            splice_cavity(old, same_points, points, dead, dead_list, cavity, links, threads);
        SCOPED_TRACE("every " + std::to_string(every) + (shuffled ? ", reversed" : "") + ", " +
                     std::to_string(threads) + " threads");
        expect_same_mesh(out, t);
      }
}

std::vector<int32_t> identity_index(size_t n) {
  std::vector<int32_t> index(n);
  std::iota(index.begin(), index.end(), 0);
  return index;
}

// An integer lattice 0..side-1 (the hull) with random points strictly inside.
std::vector<Vec3> integer_lattice_and_random(int side, int random, uint32_t seed) {
  std::vector<Vec3> p = lattice_and_random(side, 0, 0);
  for (Vec3& q : p) q = {std::round(q.x * 10), std::round(q.y * 10), std::round(q.z * 10)};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.5, side - 1.5);
  for (int i = 0; i < random; ++i) p.push_back({u(rng), u(rng), u(rng)});
  return p;
}

}  // namespace

TEST(LocalUpdate, NoPointMoved) {
  const auto p = integer_lattice_and_random(6, 200, 1);
  const Tetrahedralization t = delaunay_tetrahedralize(p);
  EXPECT_TRUE(expect_update_is_rebuild(p, t.mesh, p, identity_index(p.size())));
}

TEST(LocalUpdate, MovedInsertedAndRemovedPointsAmongCosphericalLatticePoints) {
  const int side = 8;
  auto p = integer_lattice_and_random(side, 600, 2);
  const size_t lattice = size_t(side) * side * side;
  const Tetrahedralization t = delaunay_tetrahedralize(p);
  std::mt19937 rng(9);
  std::normal_distribution<double> jitter(0, 0.05);
  std::uniform_real_distribution<double> u(0.5, side - 1.5);
  int succeeded = 0;
  for (int round = 0; round < 10; ++round) {
    std::vector<Vec3> q;
    std::vector<int32_t> index;
    for (size_t i = 0; i < p.size(); ++i) {
      if (i >= lattice && rng() % 20 == 0) continue;  // removed
      Vec3 v = p[i];
      if (i >= lattice && rng() % 3 == 0) v = v + Vec3{jitter(rng), jitter(rng), jitter(rng)};
      if (i < lattice && rng() % 50 == 0 && v.x > 0 && v.x < side - 1 && v.y > 0 &&
          v.y < side - 1 && v.z > 0 && v.z < side - 1)
        continue;  // an interior lattice point removed
      q.push_back(v);
      index.push_back(int32_t(i));
    }
    for (int k = 0; k < 20; ++k) q.push_back({u(rng), u(rng), u(rng)}), index.push_back(-1);
    succeeded += expect_update_is_rebuild(p, t.mesh, q, index);
  }
  EXPECT_GE(succeeded, 8);
}

TEST(LocalUpdate, PointMovedOntoTheCircumsphereOfLatticePoints) {
  // The sphere through the square (1..2, 1..2, 1) has its center at (1.5, 1.5, 1.25) and
  // radius 0.75: (1.5, 1.5, 2) is on it (and in the plane of the square above).
  auto p = integer_lattice_and_random(5, 40, 3);
  const Tetrahedralization t = delaunay_tetrahedralize(p);
  for (Vec3 target : {Vec3{1.5, 1.5, 2}, Vec3{1.5, 1.5, 0.5}, Vec3{2.5, 1.5, 2}}) {
    auto q = p;
    q.back() = target;
    EXPECT_TRUE(expect_update_is_rebuild(p, t.mesh, q, identity_index(p.size())));
  }
}

TEST(LocalUpdate, PointMovedOntoAnotherGivesUp) {
  auto p = integer_lattice_and_random(5, 40, 4);
  const Tetrahedralization t = delaunay_tetrahedralize(p);
  for (size_t onto : {size_t(31), p.size() - 2}) {  // a lattice point, a random one
    auto q = p;
    q.back() = p[onto];
    EXPECT_FALSE(expect_update_is_rebuild(p, t.mesh, q, identity_index(p.size())));
  }
}

TEST(LocalUpdate, EveryPointMoved) {
  auto p = integer_lattice_and_random(6, 300, 5);
  const Tetrahedralization t = delaunay_tetrahedralize(p);
  std::mt19937 rng(1);
  std::normal_distribution<double> jitter(0, 0.02);
  auto q = p;
  for (Vec3& v : q) v = v + Vec3{jitter(rng), jitter(rng), jitter(rng)};
  EXPECT_FALSE(expect_update_is_rebuild(p, t.mesh, q, identity_index(p.size())));  // the hull moved
  const size_t lattice = 6 * 6 * 6;
  for (size_t i = 0; i < p.size(); ++i)  // all but the hull's
    if (i < lattice) {
      const Vec3 v = p[i];
      const bool hull = v.x == 0 || v.y == 0 || v.z == 0 || v.x == 5 || v.y == 5 || v.z == 5;
      q[i] = hull ? v : v + Vec3{jitter(rng), jitter(rng), jitter(rng)};
    }
  EXPECT_TRUE(expect_update_is_rebuild(p, t.mesh, q, identity_index(p.size())));
}

// A mesh of several chunks of the parallel search for changed cells (32 768 cells each): on
// 1, 2 and 4 threads the same cavity, grown in the same rounds, and the rebuild's arrays.
TEST(LocalUpdate, ManyChunksOfCellsGiveTheSameCavityOnAnyThreadCount) {
  auto p = integer_lattice_and_random(14, 14000, 8);
  const Tetrahedralization t = delaunay_tetrahedralize(p);
  ASSERT_GT(t.mesh.size(), 3u * 32768);
  std::mt19937 rng(3);
  std::normal_distribution<double> jitter(0, 0.03);
  std::vector<Vec3> q;
  std::vector<int32_t> index;
  const size_t lattice = 14 * 14 * 14;
  for (size_t i = 0; i < p.size(); ++i) {
    if (i >= lattice && rng() % 50 == 0) continue;  // removed
    q.push_back(i >= lattice && rng() % 4 == 0 ? p[i] + Vec3{jitter(rng), jitter(rng), jitter(rng)}
                                               : p[i]);
    index.push_back(int32_t(i));
  }
  auto locator = make_locator("region");
  locator->build(p, t.mesh, 2);
  const Tetrahedralization rebuilt = delaunay_tetrahedralize(q);
  std::vector<LocalUpdateStats> stats(3);
  for (int k = 0; k < 3; ++k) {
    const auto local =
        local_delaunay_update(p, t.mesh, q, index, cell_finder(*locator), 1.0, stats[k], 1 << k);
    ASSERT_TRUE(local) << stats[k].fallback;
    expect_same_mesh(*local, rebuilt);
    EXPECT_EQ(stats[k].dead_cells, stats[0].dead_cells);
    EXPECT_EQ(stats[k].rounds, stats[0].rounds);
  }
  EXPECT_GT(stats[0].dead_cells, 1000u);
  // Its largest share: the cavity's own share is enough, and a hundredth of it is too small,
  // on any thread count (the search for changed cells gives up as soon as it counts more; if it
  // counted a cell twice, the exact share would fail).
  const double exact = (double(stats[0].dead_cells) + 0.5) / double(t.mesh.size());
  for (int threads : {1, 2, 4}) {
    LocalUpdateStats enough, too_small;
    EXPECT_TRUE(
        local_delaunay_update(p, t.mesh, q, index, cell_finder(*locator), exact, enough, threads))
        << enough.fallback;
    EXPECT_FALSE(local_delaunay_update(p, t.mesh, q, index, cell_finder(*locator), exact / 100,
                                       too_small, threads));
    EXPECT_EQ(too_small.fallback, "the cavity is too large");
  }
  // Once triangulated, the cavity may grow past its largest share (to twice it): a share that
  // holds only the cavity as first found is enough.
  const size_t first = stats[0].first_dead_cells;
  ASSERT_LT(first, stats[0].dead_cells);  // the rounds grew it
  const double share = (double(first) + 0.5) / double(t.mesh.size());
  for (int threads : {1, 2}) {
    LocalUpdateStats grown;
    const auto local =
        local_delaunay_update(p, t.mesh, q, index, cell_finder(*locator), share, grown, threads);
    ASSERT_TRUE(local) << grown.fallback;
    expect_same_mesh(*local, rebuilt);
    EXPECT_EQ(grown.dead_cells, stats[0].dead_cells);
  }
}

TEST(LocalUpdate, AnOldMeshOutOfCanonicalOrderOrPermutedPointsGiveTheSameArrays) {
  auto p = integer_lattice_and_random(6, 300, 6);
  const Tetrahedralization t = delaunay_tetrahedralize(p);
  std::mt19937 rng(2);
  auto q = p;
  for (size_t i = 6 * 6 * 6; i < q.size(); i += 7) q[i] = q[i] + Vec3{0.01, -0.02, 0.015};
  // The old cells reversed, each rotated by an even permutation (vertices 0, 1, 2 cycled).
  TetMesh shuffled;
  const int32_t n = int32_t(t.mesh.size());
  for (int32_t c = n - 1; c >= 0; --c) {
    const auto& v = t.mesh.cells[c];
    const auto& u = t.mesh.neighbors[c];
    shuffled.cells.push_back({v[1], v[2], v[0], v[3]});
    std::array<int32_t, 4> m{u[1], u[2], u[0], u[3]};
    for (int32_t& k : m) k = k < 0 ? -1 : n - 1 - k;
    shuffled.neighbors.push_back(m);
  }
  EXPECT_TRUE(expect_update_is_rebuild(p, shuffled, q, identity_index(p.size())));
  // This frame's points in another order than the old ones.
  std::vector<int32_t> index = identity_index(p.size());
  std::shuffle(index.begin(), index.end(), rng);
  std::vector<Vec3> permuted;
  for (int32_t i : index) permuted.push_back(q[i]);
  EXPECT_TRUE(expect_update_is_rebuild(p, t.mesh, permuted, index));
}

namespace {

// A built-in scene at about `cells` cells.
Scene small_scene(const std::string& name, double cells) {
  nlohmann::json json = load_scene(name).source;
  json.erase("spacing");
  json["target_cells"] = cells;
  return parse_scene(json, name);
}

}  // namespace

// Every built-in scene over 20 frames with resampling: each frame's local update (forced, the
// cavity of any size) is the full rebuild, and a simulation remeshing locally makes the same
// frames as one rebuilding, on 1 and 2 threads.
TEST(LocalUpdate, BuiltinScenesMakeTheFramesOfAFullRebuild) {
  int scenes = 0, all_local_frames = 0;
  for (const auto& [name, text] : builtin_scenes()) {
    SCOPED_TRACE(name);
    Scene scene;
    try {
      scene = small_scene(name, 12000);
    } catch (const InputError& e) {  // only the scenes of CGAL's sample meshes (setup.sh --data)
      EXPECT_NE(std::string(e.what()).find("setup.sh --data"), std::string::npos) << e.what();
      std::printf("%s skipped: %s\n", name.c_str(), e.what());
      continue;
    }
    ++scenes;
    for (int threads : {1, 2}) {
      SCOPED_TRACE(threads);
      SimulationSettings rebuild{threads, "region", 0, "rebuild"}, local = rebuild;
      local.remesh = "local";
      Simulation a(scene, name, rebuild), b(scene, name, local);
      int forced = 0, local_frames = 0;
      for (int k = 0; k < 20; ++k) {
        NextFrame next = a.move();
        const auto index = old_indices(a.frame().points, next.frame.points);
        forced += expect_update_is_rebuild(a.frame().points.positions, a.frame().mesh,
                                           next.frame.points.positions, index);
        a.remesh(next);
        a.relabel(next);
        a.repair(next);
        a.advance(std::move(next));
        const FrameMetrics m = b.step();
        local_frames += m.remesh_mode == "local";
        ASSERT_TRUE(a.frame().mesh.cells == b.frame().mesh.cells) << "frame " << k + 1;
        ASSERT_TRUE(a.frame().mesh.neighbors == b.frame().mesh.neighbors);
        ASSERT_TRUE(a.frame().mesh.labels == b.frame().mesh.labels);
        ASSERT_TRUE(a.frame().points.ids == b.frame().points.ids);
      }
      std::printf(
          "%s, %d thread%s: the forced local update made %d of 20 frames, the "
          "simulation %d\n",
          name.c_str(), threads, threads == 1 ? "" : "s", forced, local_frames);
      EXPECT_GT(forced, 0);
      all_local_frames += local_frames;
    }
  }
  // Every scene but the two of the cow's mesh ran, and the simulations did update locally
  // (else this compared rebuilds with rebuilds).
  EXPECT_GE(scenes, int(builtin_scenes().size()) - 2);
  EXPECT_GT(all_local_frames, 0);
}

#if !defined(NDEBUG) || defined(DDMESH_ASSERTIONS)
// With DDMESH_ASSERT on (Debug, scripts/sanitize.sh and tsan.sh), a broken invariant of the
// splice stops the program, naming it, instead of reading index -1.
TEST(SpliceDeathTest, ALinkFromADeadCellStopsTheProgram) {
  const Tetrahedralization t = delaunay_tetrahedralize(lattice_and_random(4, 20, 3));
  std::vector<int32_t> same_points(t.kept.size());
  std::iota(same_points.begin(), same_points.end(), 0);
  std::vector<uint8_t> dead(t.mesh.size(), 0);
  dead[0] = 1;
  const CavityCells cavity{{t.mesh.cells[0]}, {{-1, -1, -1, -1}}};
  EXPECT_DEATH(
      splice_cavity(t.mesh, same_points, same_points.size(), dead, {0}, cavity, {{0, 0, 0}}, 1),
      "DDMESH_ASSERT");
}
#endif
