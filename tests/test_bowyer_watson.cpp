// The Bowyer-Watson tetrahedralization against CGAL's: the same arrays on point sets full of
// ties (lattices, whose hull is flat and whose points are cospherical by the hundred),
// duplicates, random points, and the same refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "ddmesh/core/error.hpp"
#include "ddmesh/remesh/bowyer_watson.hpp"
#include "ddmesh/remesh/delaunay.hpp"

using namespace ddmesh;

namespace {

std::vector<Vec3> lattice(int side, double step, Vec3 origin = {}) {
  std::vector<Vec3> p;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) p.push_back(origin + Vec3{step * i, step * j, step * k});
  return p;
}

void add_random(std::vector<Vec3>& p, int n, Vec3 lo, Vec3 hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i)
    p.push_back({lo.x + (hi.x - lo.x) * u(rng), lo.y + (hi.y - lo.y) * u(rng),
                 lo.z + (hi.z - lo.z) * u(rng)});
}

void expect_cgals_cells(const std::vector<Vec3>& p) {
  const Tetrahedralization cgal = delaunay_tetrahedralize(p);
  const Tetrahedralization ours = bowyer_watson_tetrahedralize(p);
  EXPECT_EQ(ours.kept, cgal.kept);
  ASSERT_EQ(ours.mesh.size(), cgal.mesh.size());
  EXPECT_TRUE(ours.mesh.cells == cgal.mesh.cells);
  EXPECT_TRUE(ours.mesh.neighbors == cgal.mesh.neighbors);
  EXPECT_TRUE(ours.mesh.labels.empty());
}

std::string refusal(const std::vector<Vec3>& p, bool ours) {
  try {
    ours ? bowyer_watson_tetrahedralize(p) : delaunay_tetrahedralize(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no refusal";
}

}  // namespace

TEST(BowyerWatson, GivesCgalsCellsOnRandomPoints) {
  std::vector<Vec3> p;
  add_random(p, 3000, {0, 0, 0}, {1, 1, 1}, 1);
  expect_cgals_cells(p);
}

TEST(BowyerWatson, GivesCgalsCellsOnALatticeWhoseTiesThePerturbationBreaks) {
  expect_cgals_cells(lattice(8, 0.1));
  std::vector<Vec3> p = lattice(9, 0.1);
  add_random(p, 1500, {0.05, 0.05, 0.05}, {0.75, 0.75, 0.75}, 7);
  expect_cgals_cells(p);
}

TEST(BowyerWatson, GivesCgalsCellsWhenLaterPointsExtendAFlatHull) {
  // A lattice, then points on the planes of its faces beyond them, and lattices of other
  // steps that share those planes: the cells outside the flat hull are in conflict by the
  // perturbed circle test.
  std::vector<Vec3> p = lattice(5, 0.25);
  for (int i = -2; i <= 6; ++i)
    for (int j = -2; j <= 6; ++j) {
      p.push_back({0.25 * i, 0.25 * j, 0.0});
      p.push_back({0.25 * i, 0.0, 0.125 * j});
      p.push_back({1.0, 0.125 * i, 0.125 * j});
    }
  const std::vector<Vec3> fine = lattice(9, 0.125);
  p.insert(p.end(), fine.begin(), fine.end());
  expect_cgals_cells(p);
}

TEST(BowyerWatson, GivesCgalsCellsOnCosphericalPoints) {
  std::vector<Vec3> p;  // the octahedron's and the cube's corners, and the unit sphere's poles
  for (int s : {-1, 1})
    p.push_back({double(s), 0, 0}), p.push_back({0, double(s), 0}), p.push_back({0, 0, double(s)});
  for (int x : {-1, 1})
    for (int y : {-1, 1})
      for (int z : {-1, 1}) p.push_back(Vec3{double(x), double(y), double(z)} / std::sqrt(3.0));
  for (int i = 0; i < 24; ++i)  // on great circles: cocircular in threes and fours
    for (int k = 0; k < 3; ++k) {
      const double a = i * M_PI / 12, c = std::cos(a), s = std::sin(a);
      p.push_back(k == 0 ? Vec3{c, s, 0} : (k == 1 ? Vec3{0, c, s} : Vec3{s, 0, c}));
    }
  p.push_back({0, 0, 0});
  expect_cgals_cells(p);
}

TEST(BowyerWatson, KeepsTheLowestOfEqualPointsAsCgalDoes) {
  std::vector<Vec3> p = lattice(10, 0.1);
  add_random(p, 2000, {0, 0, 0}, {0.9, 0.9, 0.9}, 11);
  std::mt19937 rng(5);
  for (int i = 0; i < 300; ++i) {  // copies put at random places, some before their original
    const size_t from = rng() % p.size(), to = rng() % p.size();
    p.insert(p.begin() + to, p[from]);
  }
  const Tetrahedralization t = bowyer_watson_tetrahedralize(p);
  ASSERT_LT(t.kept.size(), p.size());
  expect_cgals_cells(p);
}

TEST(BowyerWatson, GivesCgalsCellsInAThinSlab) {
  std::vector<Vec3> p;
  add_random(p, 2000, {0, 0, 0}, {1, 1, 1e-3}, 3);
  for (Vec3& v : p) v.z = std::round(v.z * 4e3) / 4e3;  // on four planes only
  expect_cgals_cells(p);
}

TEST(BowyerWatson, RefusesWhatCgalRefusesWithTheSameMessage) {
  const std::vector<std::vector<Vec3>> bad = {
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},                        // too few
      {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}},  // one point
      {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {0, 0, 0}},  // a line
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {5, 7, 0}},  // a plane
  };
  for (const auto& p : bad) {
    const std::string ours = refusal(p, true);
    EXPECT_NE(ours, "no refusal");
    EXPECT_EQ(ours, refusal(p, false));
  }
}

TEST(BowyerWatson, EveryWayAFrameIsTriangulatedGivesTheSameArrays) {
  std::vector<Vec3> p = lattice(10, 0.1);
  add_random(p, 3000, {0, 0, 0}, {0.9, 0.9, 0.9}, 13);
  const Tetrahedralization cgal = delaunay_tetrahedralize(p);
  for (const bool hierarchy : {false, true})
    for (const int threads : {1, 2}) {
      SCOPED_TRACE(testing::Message() << "hierarchy " << hierarchy << ", threads " << threads);
      const Tetrahedralization t = frame_tetrahedralization(p, hierarchy, threads);
      EXPECT_EQ(t.kept, cgal.kept);
      EXPECT_TRUE(t.mesh.cells == cgal.mesh.cells);
      EXPECT_TRUE(t.mesh.neighbors == cgal.mesh.neighbors);
      EXPECT_EQ(t.mesh.triangulation != nullptr, hierarchy);
    }
}
