#include <gtest/gtest.h>

#include "ddmesh/geometry.hpp"

using namespace ddmesh;

TEST(Geometry, OutwardFacesLeaveTheOppositeVertexBehind) {
  const std::array<Vec3, 4> t = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  ASSERT_GT(orientation(t[0], t[1], t[2], t[3]), 0);
  for (int i = 0; i < 4; ++i) {
    const auto& f = kOutwardFace[i];
    EXPECT_LT(orientation(t[f[0]], t[f[1]], t[f[2]], t[i]), 0) << "face " << i;
  }
}

TEST(Geometry, OrientationIsExactNearDegeneracy) {
  // Points on the line y = x at coordinates where double arithmetic of det loses the sign.
  const Vec3 a{0.5, 0.5, 0}, b{12, 12, 0}, c{24, 24, 1};
  const Vec3 q{0.5 + 0x1p-52, 0.5, 0};  // a hair off the plane through a, b, c
  const int o = orientation(a, b, c, q);
  EXPECT_NE(o, 0);
  EXPECT_EQ(orientation(a, b, c, Vec3{0.5, 0.5, 0}), 0);
  EXPECT_EQ(orientation(a, b, c, q), -orientation(b, a, c, q));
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
