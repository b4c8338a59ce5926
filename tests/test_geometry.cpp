#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>

#include "ddmesh/core/bucket_sort.hpp"
#include "ddmesh/core/chunked.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/core/random.hpp"
#include "ddmesh/remesh/delaunay.hpp"
#include "ddmesh/sampling/disk_grid.hpp"
#include "ddmesh/surface/fans.hpp"
#include "exact_oracle.hpp"

using namespace ddmesh;

TEST(Geometry, OutwardFacesLeaveTheOppositeVertexBehind) {
  const std::array<Vec3, 4> t = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  ASSERT_GT(orientation(t[0], t[1], t[2], t[3]), 0);
  for (int i = 0; i < 4; ++i) {
    const auto& f = kOutwardFace[i];
    EXPECT_LT(orientation(t[f[0]], t[f[1]], t[f[2]], t[i]), 0) << "face " << i;
  }
}

// in_perturbed_sphere, the test the local update decides with as CGAL's rebuild does: plain
// where the point is off the sphere, and on the eight cospherical corners of a cube no cell of
// CGAL's Delaunay triangulation has another corner inside in the perturbed sense, while each
// corner outside its cells' spheres without perturbation is still outside.
TEST(Geometry, ThePerturbedSphereTestAgreesWithCgalsTriangulationOfCosphericalPoints) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
  EXPECT_TRUE(in_perturbed_sphere(a, b, c, d, Vec3{0.25, 0.25, 0.25}));
  EXPECT_FALSE(in_perturbed_sphere(a, b, c, d, Vec3{2, 2, 2}));
  std::vector<Vec3> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(Vec3{double(i & 1), double(i >> 1 & 1), double(i >> 2)});
  const TetMesh mesh = delaunay_tetrahedralize(corners).mesh;
  ASSERT_GE(mesh.size(), 5u);
  int cospherical = 0;
  for (const auto& t : mesh.cells)
    for (uint32_t v = 0; v < 8; ++v) {
      if (std::find(t.begin(), t.end(), v) != t.end()) continue;
      ++cospherical;
      EXPECT_FALSE(in_perturbed_sphere(corners[t[0]], corners[t[1]], corners[t[2]], corners[t[3]],
                                       corners[v]))
          << "corner " << v;
    }
  EXPECT_GT(cospherical, 0);
  // The same cells with one corner pulled in by 1e-9: strictly inside the spheres it was on.
  std::vector<Vec3> pulled = corners;
  pulled[7] = Vec3{1, 1, 1} * (1 - 1e-9) + Vec3{0.5, 0.5, 0.5} * 1e-9;
  bool inside_one = false;
  for (const auto& t : mesh.cells)
    if (std::find(t.begin(), t.end(), 7u) == t.end())
      inside_one = inside_one || in_perturbed_sphere(pulled[t[0]], pulled[t[1]], pulled[t[2]],
                                                     pulled[t[3]], pulled[7]);
  EXPECT_TRUE(inside_one);
}

TEST(Geometry, OrientationIsExactNearDegeneracy) {
  // Nearly coplanar points where the double determinant orientation() filters errs (checked
  // below against exact_oracle::naive_orientation, the same expression without the bound):
  // with the wrong sign, with 0 for points off the plane, or off 0 for coplanar points. The
  // filter cannot decide them, so orientation() must answer as an exact computation does.
  struct Case {
    Vec3 p, q, r, s;
  };
  const Case cases[] = {
      // The plane x = y through q, r, s, and p 2^-53 off it: the differences to s round p
      // onto the plane, and the double determinant is 0.
      {{0.5, 0x1.0000000000001p-1, 0}, {12, 12, 0}, {24, 24, 1}, {18, 18, 0}},
      {{0x1.0000000000001p-1, 0.5, 0}, {12, 12, 0}, {24, 24, 1}, {18, 18, 0}},
      // s is the double nearest to a point on the plane through p, q, r: the double
      // determinant has the wrong sign.
      {{114.625, 122.5, -17},
       {4.875, 87.375, 108},
       {46.5, -76.5, -47.375},
       {0x1.11f4414209ce0p+4, -0x1.44caad7620446p+6, -0x1.618eab21ee4fcp+3}},
      {{-121.875, 72.25, -74},
       {13.125, 110.5, 95.125},
       {15.25, -65.625, -21.5},
       {0x1.385d749c4ff24p+6, -0x1.3b5b7e96713d8p+5, 0x1.f72b5b65c4293p+5}},
      // Exactly coplanar, and the double determinant is not 0.
      {{-15.125, 87, -82.625},
       {-24.375, 9, 108},
       {-15.875, 76, -66},
       {-0x1.4b491b5bdee95p+4, 0x1.3935d2a23a645p+5, 0x1.0496c8693f551p+5}},
  };
  int signs[3] = {0, 0, 0};  // how many cases of exact sign -1, 0, +1
  for (const Case& c : cases) {
    const int exact = exact_oracle::orientation(c.p, c.q, c.r, c.s);
    ASSERT_NE(exact_oracle::naive_orientation(c.p, c.q, c.r, c.s), exact)
        << "the double determinant is right: the exact path is not reached";
    EXPECT_EQ(orientation(c.p, c.q, c.r, c.s), exact);
    EXPECT_EQ(orientation(c.q, c.p, c.r, c.s), -exact);  // odd permutations flip the sign
    EXPECT_EQ(orientation(c.s, c.q, c.r, c.p), -exact);
    ++signs[exact + 1];
  }
  EXPECT_GT(signs[0], 0);
  EXPECT_GT(signs[1], 0);
  EXPECT_GT(signs[2], 0);
}

TEST(Geometry, PointOnSharedFaceBelongsToExactlyOneCell) {
  // Two tetrahedra sharing the face (0,0,0), (3,0,0), (0,3,0); query on that face.
  const Vec3 a{0, 0, 0}, b{3, 0, 0}, c{0, 3, 0}, up{0, 0, 3}, down{0, 0, -3};
  const std::array<Vec3, 4> t1 = {a, b, c, up};
  const std::array<Vec3, 4> t2 = {a, c, b, down};
  ASSERT_GT(signed_volume(t1), 0);
  ASSERT_GT(signed_volume(t2), 0);
  // On the face, on one of its edges, at a vertex: each perturbed into one side. (At b the
  // perturbation (+x first) leaves both cells: their union does not surround b.)
  for (const Vec3 q : {Vec3{1, 1, 0}, a, Vec3{1.5, 0, 0}}) {
    EXPECT_NE(tetrahedron_contains(t1, q), tetrahedron_contains(t2, q))
        << q.x << " " << q.y << " " << q.z;
  }
  EXPECT_FALSE(tetrahedron_contains(t1, b) || tetrahedron_contains(t2, b));
  EXPECT_FALSE(tetrahedron_contains(t1, Vec3{1, 1, 5}));
  EXPECT_TRUE(tetrahedron_contains(t1, Vec3{0.5, 0.5, 0.5}));
}

TEST(Geometry, CircumcenterIsEquidistant) {
  const std::array<Vec3, 4> t = {Vec3{0.1, 0.2, 0.3}, Vec3{1.4, 0.1, -0.2}, Vec3{0.3, 1.2, 0.5},
                                 Vec3{-0.2, 0.4, 1.1}};
  const Vec3 c = circumcenter(t);
  const double r = norm(t[0] - c);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(norm(t[i] - c), r, 1e-12);
}

#include "ddmesh/io/ply.hpp"
#include "ddmesh/io/png.hpp"

namespace {

// One red triangle in the plane y = 0, facing the camera of framing({-1, -1, -1}, {1, 1, 1}).
ColoredTriangleMesh red_triangle() {
  ColoredTriangleMesh m;
  m.vertices = {{-1, 0, -1}, {1, 0, -1}, {0, 0, 1}};
  m.colors = {{{200, 0, 0}}, {{200, 0, 0}}, {{200, 0, 0}}};
  m.faces = {{0, 1, 2}};
  m.materials = {1};
  return m;
}

}  // namespace

// DiskGrid answers "is a point closer than r?" as a scan of every point does, for queries
// anywhere in a cell: points and queries snapped near the cells' faces and middles (cells of
// 2r; a query at a middle needs the cells on both sides), at distances just under and at r.
TEST(DiskGrid, FreeIsTrueExactlyWhenNoPointIsCloserThanR) {
  Rng rng(11);
  const double r = 0.1;
  const auto near_grid = [&] {  // mostly on multiples of r (faces and middles), jittered
    const auto coordinate = [&] {
      const double k = std::floor(rng.uniform(-20, 20));
      const int kind = int(rng.next() % 3);
      return kind == 0   ? k * r
             : kind == 1 ? k * r + rng.uniform(-1e-12, 1e-12)
                         : k * r + rng.uniform(0, r);
    };
    return Vec3{coordinate(), coordinate(), coordinate()};
  };
  DiskGrid grid(r);
  std::vector<Vec3> points;
  size_t busy = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 q = near_grid();
    Vec3 at = q;  // every other query just under or at r from a point, along an axis
    if (!points.empty() && i % 2) {
      at = points[rng.next() % points.size()];
      at[int(rng.next() % 3)] += (rng.next() % 2 ? 1 : -1) * r * (rng.next() % 2 ? 1.0 : 1 - 1e-9);
    }
    const bool brute = std::none_of(points.begin(), points.end(),
                                    [&](Vec3 p) { return dot(p - at, p - at) < r * r; });
    ASSERT_EQ(grid.free(at), brute) << "query " << i;
    busy += !brute;
    if (i % 3 == 0) grid.insert(q), points.push_back(q);
  }
  EXPECT_GT(busy, 500u);  // both answers asked often
  // free_but leaves one point out: the self-th inserted.
  size_t alone = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    bool brute = true;
    for (size_t j = 0; j < points.size(); ++j)
      brute = brute && (j == k || dot(points[j] - points[k], points[j] - points[k]) >= r * r);
    ASSERT_EQ(grid.free_but(points[k], int32_t(k)), brute) << "point " << k;
    EXPECT_FALSE(grid.free(points[k]));
    alone += brute;
  }
  EXPECT_GT(alone, 10u);
  EXPECT_LT(alone, points.size() - 10);
}

// overfull_edges against a count of every edge's faces by material: random faces of two
// materials, some edges given three faces of one material or four of each (and some two of
// each), a vertex with two overfull edges, one of them in both materials, and more than 16 faces
// in one (the sorted search), on more vertices than a chunk, on 1 and 2 threads.
TEST(Fans, AnEdgeIsOverfullExactlyWhenOneMaterialHasMoreThanTwoFacesAtIt) {
  Rng rng(13);
  const uint32_t n = 2 * uint32_t(kOrderedChunk) + 99;
  std::vector<std::array<uint32_t, 4>> faces;  // three corners and the material
  const auto vertex = [&] { return uint32_t(rng.next() % n); };
  for (int f = 0; f < 150000; ++f) {
    const uint32_t a = vertex(), b = vertex(), c = vertex();
    if (a != b && b != c && a != c) faces.push_back({a, b, c, uint32_t(1 + rng.next() % 2)});
  }
  for (int e = 0; e < 300; ++e) {
    const uint32_t a = vertex(), b = vertex();
    // 2: two of each material; 3: overfull in one material; 4: in both
    const int count = 2 + int(rng.next() % 3);
    for (int k = 0; k < count; ++k)
      for (uint32_t m : count == 3 ? std::vector<uint32_t>{2} : std::vector<uint32_t>{1, 2}) {
        const uint32_t c = vertex();
        if (a != b && c != a && c != b) faces.push_back({b, c, a, m});
      }
  }
  for (uint32_t k = 0; k < 3; ++k) {  // vertex 7: edges to 8 in both materials, to 9 in one
    faces.push_back({7, 8, 20 + k, 1});
    faces.push_back({7, 8, 30 + k, 2});
    faces.push_back({7, 9, 40 + k, 1});
  }
  for (uint32_t k = 0; k < 20; ++k) faces.push_back({7, 60 + k, 61 + k, 1});  // past kSmall
  std::map<std::array<uint32_t, 3>, int> count;
  std::vector<CornerLink> links;
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = f[k], b = f[(k + 1) % 3];
      ++count[{std::min(a, b), std::max(a, b), f[3]}];
      links.push_back({uint64_t(f[k]) << 32 | f[3], f[(k + 1) % 3], f[(k + 2) % 3]});
    }
  std::vector<std::pair<uint32_t, uint32_t>> expected;
  for (const auto& [e, c] : count)
    if (c > 2) expected.emplace_back(e[0], e[1]);
  expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
  EXPECT_GT(expected.size(), 100u);
  for (int threads : {1, 2})
    EXPECT_EQ(overfull_edges(group_links(links, n, threads), threads), expected) << threads;
}

// pinched_keys on corners of n faces (link edges around a cycle of n ends), shuffled: one fan,
// or two cycles joined only at the corner (pinched), small (n = 6, 8) and large (n = 40:
// past the linear search's 16 links), and an open fan (a path) of one.
TEST(Fans, ACornerIsPinchedExactlyWhenItsFacesFormTwoOrMoreFans) {
  Rng rng(5);
  for (uint32_t n : {6u, 8u, 40u}) {
    std::vector<CornerLink> links;
    const auto cycle = [&](uint32_t corner, uint32_t first_end, uint32_t count) {
      for (uint32_t k = 0; k < count; ++k)
        links.push_back({uint64_t(corner) << 32 | 1, first_end + k, first_end + (k + 1) % count});
    };
    cycle(0, 100, n);      // vertex 0: one fan
    cycle(1, 200, n / 2);  // vertex 1: two fans
    cycle(1, 300, n - n / 2);
    for (uint32_t k = 0; k + 1 < n; ++k)  // vertex 2: an open fan, one
      links.push_back({uint64_t(2) << 32 | 1, 400 + k, 401 + k});
    cycle(2, 500, 3);  // and a closed fan beside it: two
    for (size_t i = links.size(); i > 1; --i) std::swap(links[i - 1], links[rng.next() % i]);
    EXPECT_EQ(pinched_keys(links, 3),
              (std::vector<uint64_t>{uint64_t(1) << 32 | 1, uint64_t(2) << 32 | 1}))
        << n << " faces a corner";
  }
}

TEST(BucketSort, GivesStdSortsOrderAndWhereEachKeyBegins) {
  // Edges as the surface code sorts them: (low, high, face), duplicates and empty keys too.
  Rng rng(7);
  constexpr uint32_t kKeys = 50;
  std::vector<std::array<uint32_t, 3>> items;
  for (int i = 0; i < 2000; ++i) {
    const uint32_t low = uint32_t(rng.next() % kKeys) & ~1u;  // odd keys stay empty
    items.push_back({low, uint32_t(rng.next() % 8), uint32_t(rng.next() % 3)});
  }
  auto expected = items;
  std::sort(expected.begin(), expected.end());
  const auto start = bucket_sort(items, kKeys, [](const auto& e) { return e[0]; });
  EXPECT_EQ(items, expected);
  ASSERT_EQ(start.size(), kKeys + 1);
  for (uint32_t k = 0; k < kKeys; ++k) {
    const auto first =
        std::lower_bound(expected.begin(), expected.end(), std::array<uint32_t, 3>{k, 0, 0});
    EXPECT_EQ(start[k], uint32_t(first - expected.begin())) << "key " << k;
  }
  EXPECT_EQ(start[kKeys], items.size());
}

// On several threads the counting sort keeps each key's items in their order: sorted by a
// `less` that leaves ties (the third entry), the items come out as on one thread, over parts
// of more than a chunk each.
TEST(BucketSort, GivesTheSameOrderOnAnyNumberOfThreads) {
  Rng rng(9);
  constexpr uint32_t kKeys = 3000;
  std::vector<std::array<uint32_t, 3>> items;
  for (uint32_t i = 0; i < 3 * uint32_t(kOrderedChunk) + 7; ++i)
    items.push_back({uint32_t(rng.next() % kKeys), uint32_t(rng.next() % 4), i});
  const auto by_two = [](const auto& a, const auto& b) {
    return a[0] != b[0] ? a[0] < b[0] : a[1] < b[1];
  };
  auto serial = items;
  const auto serial_start = bucket_sort(
      serial, kKeys, [](const auto& e) { return e[0]; }, by_two, 1);
  EXPECT_TRUE(std::is_sorted(serial.begin(), serial.end(), by_two));
  for (int threads : {2, 3}) {
    auto parallel = items;
    const auto start = bucket_sort(
        parallel, kKeys, [](const auto& e) { return e[0]; }, by_two, threads);
    EXPECT_EQ(parallel, serial) << threads << " threads";
    EXPECT_EQ(start, serial_start) << threads << " threads";
  }
}

// The ordered loops over several chunks and a short last one: on 2 and 3 threads the serial
// loop's items in its order, and a sum of the same bits as on one thread (chunk by chunk, in
// order: not the plain serial sum, which rounds differently here).
TEST(Chunked, LoopsOnAnyNumberOfThreadsGiveTheSerialLoopsResults) {
  const size_t n = 3 * size_t(kOrderedChunk) + 5;
  std::vector<double> terms(n);
  Rng rng(3);
  for (double& t : terms) t = rng.uniform() * std::pow(10.0, double(rng.next() % 12));
  std::vector<size_t> serial;
  for (size_t i = 0; i < n; ++i)
    if (i % 7 == 0 || i + 1 == n) serial.push_back(i);
  double by_chunk = 0, plain = 0;
  for (size_t begin = 0; begin < n; begin += size_t(kOrderedChunk)) {
    double s = 0;
    for (size_t i = begin; i < std::min(n, begin + size_t(kOrderedChunk)); ++i) s += terms[i];
    by_chunk += s;
  }
  for (double t : terms) plain += t;
  ASSERT_NE(by_chunk, plain);  // else the sum's test below could not tell the orders apart
  for (int threads : {1, 2, 3}) {
    const auto items = collect_in_order<size_t>(
        n, threads, [&](size_t begin, size_t end, std::vector<size_t>& out) {
          for (size_t i = begin; i < end; ++i)
            if (i % 7 == 0 || i + 1 == n) out.push_back(i);
        });
    EXPECT_EQ(items, serial) << threads << " threads";
    EXPECT_EQ(sum_in_order(n, threads, [&](size_t i) { return terms[i]; }), by_chunk)
        << threads << " threads";
    std::vector<int> seen(n, 0);
    for_each_index(n, threads, [&](size_t i) { ++seen[i]; });
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), ptrdiff_t(n)) << threads << " threads";
    std::vector<int> parted(n, 0);
    for_each_part(n, threads, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) ++parted[i];
    });
    EXPECT_EQ(std::count(parted.begin(), parted.end(), 1), ptrdiff_t(n)) << threads << " threads";
  }
}

TEST(Render, ATriangleCoversItsPixelsInItsColorAndNothingElse) {
  const ColoredTriangleMesh m = red_triangle();
  const Camera cam = Camera::framing({Vec3{-1, -1, -1}, Vec3{1, 1, 1}}, 200, 150);
  const auto rgb = render(m, cam);
  ASSERT_EQ(rgb.size(), size_t(3 * 200 * 150));
  // The triangle's centroid, projected, is red; a picture corner is the background.
  const Vec3 c = (m.vertices[0] + m.vertices[1] + m.vertices[2]) / 3.0 - cam.center;
  const int x = int((dot(c, cam.right) / cam.half_width * 0.5 + 0.5) * 200);
  const int y = int((0.5 - dot(c, cam.up) / cam.half_height * 0.5) * 150);
  const uint8_t* px = &rgb[(size_t(y) * 200 + x) * 3];
  EXPECT_GT(px[0], 60);
  EXPECT_EQ(px[1], 0);
  EXPECT_EQ(rgb[0], rgb[1]);  // gray background
  EXPECT_GT(rgb[0], 200);
  const std::string png = encode_png(rgb, 200, 150);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

// The dark font pixels of the number at (x, y), scale 1, as a string of '#' and '.'.
std::string glyphs_at(const std::vector<uint8_t>& rgb, int width, int x, int y, int digits) {
  std::string s;
  for (int row = 1; row <= 5; ++row)
    for (int col = 1; col < digits * 4; ++col)
      s += rgb[(size_t(y + row) * width + x + col) * 3] < 100 ? '#' : '.';
  return s;
}

TEST(Render, EveryDigitHasItsOwnGlyphAndTheContactSheetNumbersItsTiles) {
  std::set<std::string> seen;
  for (long d = 0; d < 10; ++d) {
    std::vector<uint8_t> rgb(3 * 20 * 10, 128);
    draw_number(rgb, 20, 10, 2, 1, d, 1);
    EXPECT_EQ(rgb[(size_t(1) * 20 + 2) * 3], 255) << d;  // the white box's corner
    seen.insert(glyphs_at(rgb, 20, 2, 1, 1));
  }
  EXPECT_EQ(seen.size(), 10u);
  std::vector<uint8_t> seven(3 * 40 * 10, 128), twelve = seven;
  draw_number(seven, 40, 10, 0, 0, 7, 1);
  draw_number(twelve, 40, 10, 0, 0, 12, 1);
  // A number clipped at the picture's edge writes nothing outside it.
  std::vector<uint8_t> edge(3 * 4 * 4, 128);
  draw_number(edge, 4, 4, 2, 2, 123456, 2);
  EXPECT_EQ(edge[0], 128);
  // Two gray 30 x 30 pictures, not shrunk, two a row: frames 7 and 12 in their corners
  // (at 4, 4, drawn at scale 3: read every third pixel).
  const std::vector<std::vector<uint8_t>> pictures(2, std::vector<uint8_t>(3 * 60 * 60, 128));
  int sw = 0, sh = 0;
  const auto sheet = contact_sheet(pictures, {7, 12}, 60, 60, 2, 1, sw, sh);
  ASSERT_EQ(sw, 120);
  ASSERT_EQ(sh, 60);
  auto scaled_glyphs = [&](int ox, int digits) {
    std::vector<uint8_t> one(3 * 40 * 10, 128);
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < digits * 4 + 1; ++x)
        for (int c = 0; c < 3; ++c)
          one[(size_t(y) * 40 + x) * 3 + c] =
              sheet[(size_t(4 + 3 * y) * sw + ox + 4 + 3 * x) * 3 + c];
    return glyphs_at(one, 40, 0, 0, digits);
  };
  EXPECT_EQ(scaled_glyphs(0, 1), glyphs_at(seven, 40, 0, 0, 1));
  EXPECT_EQ(scaled_glyphs(60, 2), glyphs_at(twelve, 40, 0, 0, 2));
  EXPECT_NE(glyphs_at(seven, 40, 0, 0, 1), glyphs_at(twelve, 40, 0, 0, 1));
}

TEST(Render, OutlinedFacesHaveDarkEdgesAndAColoredMiddle) {
  const ColoredTriangleMesh m = red_triangle();
  const Camera cam = Camera::framing({Vec3{-1, -1, -1}, Vec3{1, 1, 1}}, 200, 150);
  const auto plain = render(m, cam);
  const auto outlined = render(m, cam, {1});
  // Pixels the triangle covers: in the outlined picture, the ones along its edges are darker,
  // the others are as in the plain one.
  size_t covered = 0, darker = 0, same = 0;
  for (size_t p = 0; p < plain.size(); p += 3) {
    if (plain[p + 1] != 0) continue;  // background (gray) has green; the triangle has none
    ++covered;
    if (outlined[p] < plain[p]) ++darker;
    if (outlined[p] == plain[p]) ++same;
  }
  ASSERT_GT(covered, 1000u);
  EXPECT_GT(darker, 50u);             // a pixel-wide rim
  EXPECT_LT(darker, covered / 4);     // only a rim
  EXPECT_EQ(darker + same, covered);  // nothing else changes
}

namespace {

// Two triangles of materials 1 and 2 with vertices of their own, and a vertex on no face.
ColoredTriangleMesh two_materials() {
  ColoredTriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {3, 0, 0}, {2, 1, 0}, {9, 9, 9}};
  m.colors.assign(7, {{10, 20, 30}});
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  m.materials = {1, 2};
  return m;
}

}  // namespace

TEST(Ply, EachVertexCarriesTheMaterialOfItsFacesAndFacesOnlyTheirIndices) {
  const std::string ply = encode_ply(two_materials(), "test");
  const size_t body = ply.find("end_header\n") + 11;
  ASSERT_NE(ply.find("property int material\nelement face 2\n"
                     "property list uchar int vertex_indices\nend_header\n"),
            std::string::npos)
      << ply.substr(0, body);
  ASSERT_EQ(ply.size(), body + 7 * 19 + 2 * 13);
  const int32_t expected[7] = {1, 1, 1, 2, 2, 2, 0};
  for (int v = 0; v < 7; ++v) {
    int32_t material;
    std::memcpy(&material, ply.data() + body + v * 19 + 15, 4);
    EXPECT_EQ(material, expected[v]) << v;
  }
  int32_t last_index;  // the second face's last index, the file's last bytes
  std::memcpy(&last_index, ply.data() + ply.size() - 4, 4);
  EXPECT_EQ(last_index, 5);
}

TEST(Ply, AVertexOnFacesOfTwoMaterialsIsRefused) {
  ColoredTriangleMesh m = two_materials();
  m.faces[1] = {2, 4, 5};  // vertex 2 is on material 1's face too
  EXPECT_THROW(encode_ply(m, "test"), std::logic_error);
}
