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

// How strictly a mesh file is read.
struct MeshRules {
  // Refuse any defect (a hole, a non-manifold edge or vertex, intersecting faces), as ddmesh
  // did before it decided meshes by their winding number; the scene's "strict".
  bool strict = false;
  // With strict: accept intersecting faces (the scene's "allow_self_intersections"; without
  // strict, intersecting faces are accepted anyway).
  bool allow_self_intersections = false;
};

// What ddmesh sees in a mesh file (`ddmesh check`).
struct MeshReport {
  size_t vertices = 0, faces = 0;  // faces after triangulating polygons
  bool closed = false, manifold = false;
  size_t self_intersections = 0;  // pairs of intersecting faces
  size_t overlaps = 0;            // of those, pairs from different components
  size_t boundary_edges = 0;      // edges used more often in one direction than the other
  size_t holes = 0;               // connected pieces of them, each closed by a cap
  // Of the solid's volume (winding number above 1/2), the share where the winding number is
  // in [0.3, 0.7], estimated on a 48^3 grid around the mesh; 0 for a closed mesh. A small
  // hole leaves a thin lens of such values across it, a large one a wide band.
  double ambiguous_share = 0;
  size_t components = 0;
  bool genus_known = false;  // a manifold mesh, holes closed by their caps
  int64_t genus = 0;         // then: components - chi / 2 of the closed-up surface
  // Set once the mesh is read far enough to be measured (volume, area, box, sharp edges,
  // genus); a mesh refused before that (a strict rule, self-intersections) is not.
  bool measured = false;
  double volume = 0, area = 0;  // volume: the integral of the winding number (overlaps count twice)
  Vec3 lo, hi;                  // bounding box
  size_t sharp_edges = 0;       // edges whose faces meet at more than kSharpAngle
  std::vector<std::string> warnings;  // defects ddmesh accepts, each named with where it is
  std::string problem;                // empty when ddmesh accepts the mesh, else why not

  bool acceptable() const { return problem.empty(); }
};

// Angle between face normals above which an edge is a sharp feature, in degrees.
constexpr double kSharpAngleDeg = 40;
// A mesh is refused when more than this share of its solid has a winding number in [0.3, 0.7]
// (MeshReport::ambiguous_share): a hole too large for the winding number to close.
constexpr double kMaxAmbiguousShare = 0.1;

// Reads and checks a mesh file. Never throws for a bad mesh: the report says what is wrong
// (file, vertex or face index) in `problem`, and what it accepts in `warnings`.
MeshReport check_mesh(const std::string& path, const MeshRules& rules = {});

// The solid of the mesh in `path`: where its generalized winding number (winding_number.hpp)
// exceeds 1/2. check_mesh must accept the mesh (else InputError with its problem): a closed
// manifold mesh free of self-intersections; or, unless rules.strict, one with holes that its
// winding number closes (less than kMaxAmbiguousShare of the solid ambiguous), non-manifold
// edges or vertices, intersecting faces or overlapping parts (the solid is the union of the
// parts), each a warning in `report`. Each connected component is oriented outward (a closed
// manifold mesh free of self-intersections by CGAL's orient_to_bound_a_volume, so that nested
// shells bound cavities; others each by the sign of its volume, holes closed by their caps).
// With `fit`, the mesh is first centered and scaled uniformly so that its bounding box's
// largest side is `fit`. Distances are to the faces and the holes' caps (an AABB tree); sharp
// edges are sampled as features; surface samples are drawn from the faces and the caps.
std::unique_ptr<Solid> make_mesh_solid(const std::string& path, std::optional<double> fit,
                                       Transform t, const MeshRules& rules = {},
                                       MeshReport* report = nullptr);

// The winding number of a closed triangle mesh around each query point, decided exactly (the
// reference the solids' fast WindingNumber is tested against): the signed crossings of the ray from
// the point along +x, by exact orientation signs, with Simulation of Simplicity (Edelsbrunner and
// Muecke 1990) on the query point for the degenerate cases: a point q is decided as q + (e, e^2,
// e^3), e -> 0+, so that a point on a face, an edge or a vertex gets the winding number of the
// points just beyond it in that direction. The winding number of a point off the surface does not
// depend on the ray. The triangles crossed are found by CGAL's AABB tree and decided by CGAL's
// predicates alone.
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
