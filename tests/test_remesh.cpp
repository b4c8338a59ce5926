// Remeshing: canonical cell arrays (whatever the insertion order or thread count), the
// parallel rebuild, and the local update against a full rebuild.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "ddmesh/delaunay.hpp"
#include "ddmesh/remesh/canonical.hpp"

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

