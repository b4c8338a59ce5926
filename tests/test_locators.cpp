// Every locator against the exact oracle (exact_oracle.hpp), on random Delaunay meshes.
#include <gtest/gtest.h>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/core/random.hpp"
#include "ddmesh/locate/brute_force.hpp"
#include "ddmesh/locate/compact_grid.hpp"
#include "ddmesh/locate/fast_grid.hpp"
#include "ddmesh/locate/region_grid.hpp"
#include "ddmesh/locate/relabel.hpp"
#include "ddmesh/remesh/delaunay.hpp"
#include "exact_oracle.hpp"

using namespace ddmesh;

namespace {

struct TestMesh {
  std::vector<Vec3> points;
  TetMesh mesh;
};

// Random points in [0, s]^3 plus the cube's corners, so that the hull is the cube.
// With `integer`, coordinates are multiples of 6, so that face centroids and edge midpoints
// of the mesh are exact doubles lying exactly on faces and edges.
TestMesh random_mesh(size_t n, uint64_t seed, bool integer) {
  Rng rng(seed);
  const double s = integer ? 600 : 1;
  TestMesh t;
  for (int k = 0; k < 8; ++k) t.points.push_back({k & 1 ? s : 0, k & 2 ? s : 0, k & 4 ? s : 0});
  for (size_t i = 0; i < n; ++i) {
    Vec3 p{rng.uniform(0, s), rng.uniform(0, s), rng.uniform(0, s)};
    if (integer) p = {6 * std::floor(p.x / 6), 6 * std::floor(p.y / 6), 6 * std::floor(p.z / 6)};
    t.points.push_back(p);
  }
  auto tet = delaunay_tetrahedralize(t.points, /*keep_triangulation=*/true);
  std::vector<Vec3> kept;
  for (uint32_t i : tet.kept) kept.push_back(t.points[i]);
  t.points = kept;
  t.mesh = std::move(tet.mesh);
  return t;
}

std::array<Vec3, 4> corners(const TestMesh& t, int32_t c) {
  const auto& v = t.mesh.cells[c];
  return {t.points[v[0]], t.points[v[1]], t.points[v[2]], t.points[v[3]]};
}

// Queries inside, outside, at vertices, at face centroids and edge midpoints.
std::vector<Vec3> queries_for(const TestMesh& t, uint64_t seed, double s) {
  Rng rng(seed);
  std::vector<Vec3> q;
  for (int i = 0; i < 3000; ++i)
    q.push_back({rng.uniform(0, s), rng.uniform(0, s), rng.uniform(0, s)});
  for (int i = 0; i < 500; ++i)
    q.push_back({rng.uniform(-s, 2 * s), rng.uniform(-s, 2 * s), rng.uniform(-s, 2 * s)});
  for (size_t i = 0; i < t.points.size(); i += 3) q.push_back(t.points[i]);
  for (size_t c = 0; c < t.mesh.size(); c += 7) {
    const auto p = corners(t, int32_t(c));
    const Vec3 on_face = (p[0] + p[1] + p[2]) / 3.0;
    q.push_back(on_face);
    q.push_back((p[1] + p[3]) / 2.0);
    // A hair off the face, where double orientation tests cannot decide.
    const Vec3 n = cross(p[1] - p[0], p[2] - p[0]);
    q.push_back(on_face + (1e-14 * s / norm(n)) * n);
    q.push_back(on_face - (1e-14 * s / norm(n)) * n);
  }
  return q;
}

// A vertex near q for the walk's start, or -1 for a third of the queries (the jump grid).
int32_t near_vertex_for(const TestMesh& t, size_t i) {
  return i % 3 == 0 ? -1 : int32_t(mix64(i) % t.points.size());
}

// The exact oracle's cell for each query (tests/exact_oracle.hpp), -1 outside the hull.
std::vector<int32_t> oracle_cells(const TestMesh& t, const std::vector<Vec3>& queries) {
  const exact_oracle::Locator oracle(t.points, t.mesh);
  std::vector<int32_t> cells(queries.size());
  for (size_t i = 0; i < queries.size(); ++i) cells[i] = oracle.locate(queries[i]);
  return cells;
}

// Labels the queries get from the cells: labels[cell], air outside.
std::vector<Label> labels_of(const std::vector<int32_t>& cells, const std::vector<Label>& labels) {
  std::vector<Label> out(cells.size(), kAir);
  for (size_t i = 0; i < cells.size(); ++i)
    if (cells[i] >= 0) out[i] = labels[cells[i]];
  return out;
}

// `locator` answers every query with the exact oracle's cell `expected`, one at a time and in a
// batch, and labels them as those cells are labeled.
void expect_matches_oracle(const TestMesh& t, const std::vector<Vec3>& queries,
                           const std::vector<int32_t>& expected, double s, PointLocator& locator,
                           const std::string& name) {
  locator.build(t.points, t.mesh, 2);
  size_t found = 0;
  LocateCounters counters;
  std::vector<int32_t> near(queries.size());
  for (size_t i = 0; i < queries.size(); ++i) {
    const Vec3 q = queries[i];
    near[i] = near_vertex_for(t, i);
    const int32_t g = locator.locate(q, near[i], counters);
    ASSERT_EQ(g, expected[i]) << name << ": query " << i << " at " << q.x << " " << q.y << " "
                              << q.z;
    const bool in_closed_cube =
        q.x >= 0 && q.y >= 0 && q.z >= 0 && q.x <= s && q.y <= s && q.z <= s;
    const bool in_open_cube = q.x > 0 && q.y > 0 && q.z > 0 && q.x < s && q.y < s && q.z < s;
    if (in_open_cube) EXPECT_GE(g, 0) << name << ": a point inside the hull was not found";
    if (!in_closed_cube) EXPECT_EQ(g, -1) << name << ": a point outside the hull was found";
    found += g >= 0;
  }
  EXPECT_GT(found, queries.size() / 2);
  EXPECT_EQ(locator.locate_all(queries, near, 2, counters), expected) << name;
  std::vector<Label> labels(t.mesh.size());
  for (size_t c = 0; c < labels.size(); ++c) labels[c] = Label(mix64(c) % 3);
  EXPECT_EQ(locator.label_all(queries, near, labels, 2, counters), labels_of(expected, labels))
      << name;
}

void expect_all_match_oracle(const TestMesh& t, const std::vector<Vec3>& queries, double s) {
  const auto expected = oracle_cells(t, queries);
  for (const std::string& name : locator_names()) {
    auto locator = make_locator(name);
    expect_matches_oracle(t, queries, expected, s, *locator, name);
  }
}

}  // namespace

TEST(Locators, MatchTheExactOracleOnRandomMesh) {
  const TestMesh t = random_mesh(3000, 7, false);
  expect_all_match_oracle(t, queries_for(t, 11, 1.0), 1.0);
}

TEST(Locators, MatchTheExactOracleOnFacesEdgesAndVertices) {
  const TestMesh t = random_mesh(2000, 8, true);
  // The face centroids and edge midpoints queries_for adds lie exactly on their face, edge.
  for (size_t c = 0; c < t.mesh.size(); c += 7) {
    const auto p = corners(t, int32_t(c));
    ASSERT_EQ(exact_oracle::orientation(p[0], p[1], p[2], (p[0] + p[1] + p[2]) / 3.0), 0);
    const Vec3 mid = (p[1] + p[3]) / 2.0;
    ASSERT_EQ(exact_oracle::orientation(p[1], p[3], p[0], mid), 0);
    ASSERT_EQ(exact_oracle::orientation(p[1], p[3], p[2], mid), 0);
  }
  expect_all_match_oracle(t, queries_for(t, 12, 600.0), 600.0);
}

TEST(Locators, GridsMatchTheExactOracleAtOtherDensities) {
  const TestMesh t = random_mesh(1500, 9, false);
  const auto queries = queries_for(t, 13, 1.0);
  const auto expected = oracle_cells(t, queries);
  for (double rho : {0.05, 0.5, 4.0}) {
    CompactGrid grid(rho);
    FastGrid fast(rho);
    expect_matches_oracle(t, queries, expected, 1.0, grid, "grid");
    expect_matches_oracle(t, queries, expected, 1.0, fast, "grid+");
  }
}

TEST(FastGrid, ListsAreShorterThanTheLiteralGrids) {
  // Surface samples of a sphere and a coarse lattice: large flat tetrahedra.
  Rng rng(5);
  TestMesh t;
  for (int i = 0; i < 4000; ++i) {
    const double z = rng.uniform(-1, 1), a = rng.uniform(0, 6.283185307179586);
    const double r = std::sqrt(1 - z * z);
    t.points.push_back({r * std::cos(a), r * std::sin(a), z});
  }
  for (int i = 0; i <= 6; ++i)
    for (int j = 0; j <= 6; ++j)
      for (int k = 0; k <= 6; ++k)
        t.points.push_back({-1.6 + 0.53 * i, -1.6 + 0.53 * j, -1.6 + 0.53 * k});
  t.mesh = delaunay_tetrahedralize(t.points).mesh;
  CompactGrid grid(1.0);
  FastGrid fast(1.0);
  grid.build(t.points, t.mesh, 1);
  fast.build(t.points, t.mesh, 2);
  EXPECT_LT(fast.list_entries(), grid.list_entries() / 2)
      << fast.list_entries() << " vs " << grid.list_entries();
}

TEST(CompactGrid, ThesisLayoutOfArrays) {
  // M = rho N grid cells within rounding, and every tetrahedron in one list at least.
  const TestMesh t = random_mesh(2000, 10, false);
  CompactGrid grid(1.0);
  grid.build(t.points, t.mesh, 1);
  const auto r = grid.resolution();
  const double M = double(r[0] * r[1] * r[2]);
  EXPECT_GT(M, 0.6 * double(t.mesh.size()));
  EXPECT_LT(M, 1.6 * double(t.mesh.size()));
  EXPECT_GE(grid.list_entries(), t.mesh.size());  // every tetrahedron is in one list at least
}

TEST(Locators, RefuseAGridThatWouldNotFitInMemory) {
  const TestMesh t = random_mesh(200, 11, false);
  for (const std::string name : {"grid", "grid+", "walk", "region"}) {
    auto locator = make_locator(name, 1e12);
    try {
      locator->build(t.points, t.mesh, 2);
      FAIL() << name << ": expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("memory"), std::string::npos) << e.what();
    }
  }
}

TEST(Relabel, EveryLocatorGivesTheBruteForceLabelsOnAnyThreadCount) {
  const TestMesh t = random_mesh(2500, 12, false);
  std::vector<Label> labels(t.mesh.size());
  for (size_t c = 0; c < labels.size(); ++c) labels[c] = Label(mix64(c) % 3);
  Rng rng(3);
  std::vector<Vec3> q;
  std::vector<int32_t> near;
  for (int i = 0; i < 5000; ++i) {
    q.push_back({rng.uniform(-0.1, 1.1), rng.uniform(-0.1, 1.1), rng.uniform(-0.1, 1.1)});
    near.push_back(near_vertex_for(t, size_t(i)));
  }
  BruteForceLocator brute;
  brute.build(t.points, t.mesh, 1);
  LocateCounters sb;
  const auto expected = relabel(brute, labels, q, near, 1, &sb);
  EXPECT_EQ(expected, labels_of(oracle_cells(t, q), labels));
  EXPECT_GT(sb.outside, 0u);
  for (const std::string name : {"grid", "grid+", "walk", "walk-lagrange", "region", "cgal"}) {
    auto locator = make_locator(name);
    LocateCounters s1;
    // Built and queried on 1, 2 and 4 threads: the same labels after the same work.
    for (int threads : {1, 2, 4}) {
      locator->build(t.points, t.mesh, threads);
      LocateCounters st;
      EXPECT_EQ(relabel(*locator, labels, q, near, threads, &st), expected)
          << name << ", " << threads << " threads";
      if (threads == 1) s1 = st;
      EXPECT_EQ(st.outside, sb.outside) << name << ", " << threads << " threads";
      EXPECT_EQ(st.inside_tests, s1.inside_tests) << name << ", " << threads << " threads";
      EXPECT_EQ(st.walk_steps, s1.walk_steps) << name << ", " << threads << " threads";
      EXPECT_EQ(st.by_region, s1.by_region) << name << ", " << threads << " threads";
    }
  }
}

namespace {

// Labels that form regions, as materials do: 1 in a ball, 2 in a slab, 0 (air) elsewhere,
// decided by each cell's centroid.
std::vector<Label> region_labels(const TestMesh& t, double s) {
  std::vector<Label> labels(t.mesh.size(), kAir);
  for (size_t c = 0; c < labels.size(); ++c) {
    const auto p = corners(t, int32_t(c));
    const Vec3 m = (p[0] + p[1] + p[2] + p[3]) / 4.0;
    if (norm(m - Vec3{0.35 * s, 0.5 * s, 0.5 * s}) < 0.25 * s)
      labels[c] = 1;
    else if (m.x > 0.7 * s && m.x < 0.9 * s)
      labels[c] = 2;
  }
  return labels;
}

// Queries everywhere a region grid could go wrong: random ones inside and outside the hull,
// vertices, points on and a hair off every surface face (between two labels), edge midpoints
// of surface faces, and the region grid's own grid cell corners.
std::vector<Vec3> region_queries(const TestMesh& t, const std::vector<Label>& labels, double s) {
  std::vector<Vec3> q = queries_for(t, 21, s);
  for (size_t c = 0; c < t.mesh.size(); ++c)
    for (int i = 0; i < 4; ++i) {
      const int32_t other = t.mesh.neighbors[c][i];
      if (other >= 0 && labels[other] == labels[c]) continue;
      const auto p = corners(t, int32_t(c));
      const auto& f = kOutwardFace[i];
      const Vec3 a = p[f[0]], b = p[f[1]], d = p[f[2]];
      const Vec3 on = (a + b + d) / 3.0, n = cross(b - a, d - a);
      q.push_back(on);
      q.push_back((a + b) / 2.0);
      q.push_back(on + (1e-14 * s / norm(n)) * n);
      q.push_back(on - (1e-14 * s / norm(n)) * n);
    }
  const UniformGrid g = UniformGrid::around(t.points, 2.0 * double(t.mesh.size()));
  for (int64_t z = 0; z <= g.res[2]; z += 3)
    for (int64_t y = 0; y <= g.res[1]; y += 2)
      for (int64_t x = 0; x <= g.res[0]; ++x)
        q.push_back(g.lo + Vec3{double(x) * g.cell_size.x, double(y) * g.cell_size.y,
                                double(z) * g.cell_size.z});
  return q;
}

}  // namespace

TEST(RegionGrid, LabelsMatchBruteForceWhereMaterialsFormRegions) {
  // region and grid+ both label from material regions; each at several densities.
  for (const bool integer : {false, true}) {
    const double s = integer ? 600 : 1;
    const TestMesh t = random_mesh(3000, 14, integer);
    const auto labels = region_labels(t, s);
    const auto q = region_queries(t, labels, s);
    BruteForceLocator brute;
    brute.build(t.points, t.mesh, 1);
    LocateCounters sb;
    const auto expected = relabel(brute, labels, q, {}, 1, &sb);
    EXPECT_EQ(expected, labels_of(oracle_cells(t, q), labels)) << "integer " << integer;
    TetMesh labeled = t.mesh;
    labeled.labels = labels;
    for (double density : {0.3, 2.0, 8.0}) {
      RegionGrid region(density);
      FastGrid fast(density);
      for (PointLocator* locator : std::initializer_list<PointLocator*>{&region, &fast}) {
        const std::string name = locator == &region ? "region" : "grid+";
        for (int threads : {1, 2, 4}) {
          locator->build(t.points, labeled, threads);
          LocateCounters st;
          EXPECT_EQ(relabel(*locator, labels, q, {}, threads, &st), expected)
              << name << ", density " << density << ", " << threads << " threads, integer "
              << integer;
          EXPECT_EQ(st.outside, sb.outside) << name;
          EXPECT_GT(st.by_region, q.size() / 5) << name << ", density " << density;
        }
      }
      EXPECT_GT(region.known_fraction(), 0.2) << density;
    }
    // Of the random queries (the first 3000, inside the hull), most are labeled from the grid.
    RegionGrid region;
    region.build(t.points, labeled, 2);
    LocateCounters st;
    const std::vector<Vec3> random(q.begin(), q.begin() + 3000);
    relabel(region, labels, random, {}, 1, &st);
    EXPECT_GT(st.by_region, random.size() / 2);
  }
}

TEST(RegionGrid, AnUnlabeledMeshWalksEveryQuery) {
  const TestMesh t = random_mesh(1000, 15, false);
  const auto labels = region_labels(t, 1);  // given to relabel, not to the mesh
  const auto q = queries_for(t, 22, 1);
  BruteForceLocator brute;
  brute.build(t.points, t.mesh, 1);
  RegionGrid region;
  region.build(t.points, t.mesh, 2);
  EXPECT_EQ(region.known_fraction(), 0.0);
  LocateCounters st;
  EXPECT_EQ(relabel(region, labels, q, {}, 2, &st), relabel(brute, labels, q, {}, 1, nullptr));
  EXPECT_EQ(st.by_region, 0u);
}

TEST(Delaunay, RefusesFewerThanFourPointsAndCoplanarPoints) {
  EXPECT_THROW(delaunay_tetrahedralize({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), InputError);
  std::vector<Vec3> flat;
  for (int i = 0; i < 50; ++i) flat.push_back({double(i % 7), double(i / 7), 0});
  try {
    delaunay_tetrahedralize(flat);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plane"), std::string::npos) << e.what();
  }
}

TEST(Delaunay, MergesDuplicatePointsAndOrientsCellsPositively) {
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {1, 1, 1}};
  const auto t = delaunay_tetrahedralize(p);
  EXPECT_EQ(t.kept.size(), 5u);
  for (const auto& c : t.mesh.cells) {
    std::array<Vec3, 4> q;
    for (int i = 0; i < 4; ++i) q[i] = p[t.kept[c[i]]];
    EXPECT_GT(signed_volume(q), 0);
  }
}
