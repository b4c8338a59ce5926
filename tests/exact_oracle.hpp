// Test-only oracle for point location with its own exact arithmetic (CGAL's exact number type,
// in exact_oracle.cpp only), independent of src/ddmesh/geometry.*: a bug in the library's
// predicate shows as a disagreement with it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/core/vec3.hpp"

namespace exact_oracle {

using ddmesh::Vec3;

// Sign of det[q-p, r-p, s-p], computed exactly: +1 when (p, q, r, s) is positively oriented,
// -1 when negative, 0 when coplanar.
int orientation(Vec3 p, Vec3 q, Vec3 r, Vec3 s);

// The same determinant's sign computed in plain doubles, in the form orientation() filters
// (geometry.hpp: -det[p-s, q-s, r-s]), with no error bound: what the filter alone would say.
int naive_orientation(Vec3 p, Vec3 q, Vec3 r, Vec3 s);

// Whether q lies in the positively oriented tetrahedron t, exactly. A point on the boundary is
// decided as geometry.hpp documents: q is moved to q + (e, e^2, e^3) for an infinitesimal e > 0.
// Re-derived here: with D_i(x) the orientation determinant of t with vertex i replaced by x
// (affine in x), q is inside when every D_i(q + (e, e^2, e^3)) > 0, whose sign is that of
// D_i(q), or when D_i(q) = 0 that of the first non-zero of dD_i/dx, dD_i/dy, dD_i/dz.
bool contains(const std::array<Vec3, 4>& t, Vec3 q);

// Every cell of `mesh` containing q by contains(): by the perturbation, exactly one when q is
// inside the hull of a triangulation, none outside (never more than one).
class Locator {
 public:
  //   positions  #V vertex positions, kept by reference
  //   mesh       #C cells over them, kept by reference
  Locator(const std::vector<Vec3>& positions, const ddmesh::TetMesh& mesh);
  // The cells containing q, in increasing order.
  std::vector<int32_t> containing(Vec3 q) const;
  // The one cell containing q, or -1; fails the calling test when several do.
  int32_t locate(Vec3 q) const;

 private:
  const std::vector<Vec3>& positions_;
  const ddmesh::TetMesh& mesh_;
  std::vector<std::array<Vec3, 2>> boxes_;  // #C bounding boxes: a point strictly outside one
                                            // stays outside its cell after the perturbation
};

}  // namespace exact_oracle
