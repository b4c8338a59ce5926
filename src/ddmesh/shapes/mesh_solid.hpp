// ddmesh: solids bounded by closed triangle meshes read from OFF, OBJ, STL or PLY files.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ddmesh/shapes/solid.hpp"

namespace ddmesh {

// What ddmesh sees in a mesh file (`ddmesh check`).
struct MeshReport {
  size_t vertices = 0, faces = 0;  // faces after triangulating polygons
  bool closed = false, manifold = false;
  size_t self_intersections = 0;  // pairs of intersecting faces
  size_t components = 0;
  int64_t genus = 0;  // of a closed manifold mesh: components - chi / 2
  double volume = 0, area = 0;
  Vec3 lo, hi;             // bounding box
  size_t sharp_edges = 0;  // edges whose faces meet at more than kSharpAngle
  std::string problem;     // empty when ddmesh accepts the mesh, else why not

  bool acceptable() const { return problem.empty(); }
};

// Angle between face normals above which an edge is a sharp feature, in degrees.
constexpr double kSharpAngleDeg = 40;

// Reads and checks a mesh file. Never throws for a bad mesh: the report says what is wrong
// (file, vertex or face index) in `problem`.
MeshReport check_mesh(const std::string& path);

// The solid bounded by the mesh in `path`, which check_mesh must accept (else InputError
// with its problem), or, with allow_self_intersections, accept but for intersecting faces
// (the inside of such a mesh is where its winding number, winding_numbers below, is not 0, so
// that where two parts overlap is inside). With `fit`, the mesh is first centered and scaled
// uniformly so that its bounding box's largest side is `fit`. Inside tests of other meshes use
// CGAL's Side_of_triangle_mesh over an AABB tree, distances the same tree; sharp edges are
// sampled as features.
std::unique_ptr<Solid> make_mesh_solid(const std::string& path, std::optional<double> fit,
                                       Transform t, bool allow_self_intersections = false);

// The winding number of a closed triangle mesh around each query point, decided exactly: the
// signed crossings of the ray from the point along +x, by exact orientation signs, with
// Simulation of Simplicity (Edelsbrunner and Muecke 1990) on the query point for the
// degenerate cases: a point q is decided as q + (e, e^2, e^3), e -> 0+, so that a point on a
// face, an edge or a vertex gets the winding number of the points just beyond it in that
// direction. The winding number of a point off the surface does not depend on the ray.
//   vertices  #V positions
//   faces     #F by 3 indices into vertices: a closed mesh (each edge in two faces, oppositely
//             oriented), which may intersect itself
//   queries   #Q points
// Returns #Q winding numbers: for an outward oriented mesh, 1 inside a part, 2 where two parts
// overlap, 0 outside.
std::vector<int> winding_numbers(const std::vector<Vec3>& vertices,
                                 const std::vector<std::array<std::size_t, 3>>& faces,
                                 const std::vector<Vec3>& queries);

}  // namespace ddmesh
