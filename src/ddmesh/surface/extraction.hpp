// ddmesh: the surface of a labeled mesh (the faces between cells of different labels) and the
// classes of its vertices.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/core/geometry.hpp"
#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

// The surface of one material as an indexed triangle mesh.
//   vertices  #SV frame vertex index of each surface vertex
//   faces     #SF by 3 indices into `vertices`, oriented outwards from the material
//   across    #SF label of the cell on the other side of each face (air for the hull)
struct MaterialSurface {
  Label material = kAir;
  std::vector<uint32_t> vertices;
  std::vector<std::array<uint32_t, 3>> faces;
  std::vector<Label> across;
};

// Surfaces of every non-air material present in the mesh, by increasing material id. A face
// of a material cell is on the surface when the cell across it has another label or there is
// none (the hull counts as air). A face between two materials is in both surfaces, once
// each way round. The same surfaces on any number of threads.
std::vector<MaterialSurface> material_surfaces(const TetMesh& mesh, int threads = 1);

// Unit normals of a surface's vertices (by its local index): the sum of their faces'
// area-weighted normals, at positions[index_of[v]] of each frame vertex v (positions[v] when
// index_of is null). A face with a vertex whose index_of is -1 (a point a motion dropped) is
// left out; a vertex on no face kept gets 0.
std::vector<Vec3> vertex_normals(const MaterialSurface& s, const std::vector<Vec3>& positions,
                                 const std::vector<int32_t>* index_of = nullptr);

// Calls face(m, corners, across) for each face of cell c on a surface (none if c is air), in
// the order of its faces:
//   m        the cell's material
//   corners  the face's three frame vertices, oriented outwards from the cell
//   across   the label across the face (air for the hull)
template <typename Face>
[[gnu::always_inline]] inline void for_each_surface_face_of(const TetMesh& mesh, size_t c,
                                                            Face face) {
  const Label m = mesh.labels[c];
  if (m == kAir) return;
  for (int i = 0; i < 4; ++i) {
    const int32_t n = mesh.neighbors[c][i];
    if (n >= 0 && mesh.labels[n] == m) continue;
    const auto& v = mesh.cells[c];
    const auto& f = kOutwardFace[i];
    face(m, std::array<uint32_t, 3>{v[f[0]], v[f[1]], v[f[2]]}, n >= 0 ? mesh.labels[n] : kAir);
  }
}

// Vertex classes of the thesis (chapter 3.1).
enum class VertexClass : uint8_t {
  kAirOnly,  // every incident cell is air
  kBorder,   // on the boundary between two labels (air included; the hull counts as air)
  kFloater,  // inside one object: every incident cell has the same non-air label
};

// Class of each of the #V vertices, found on `threads` threads (the same classes on any).
//   surfaces  material_surfaces(mesh)
std::vector<VertexClass> classify_vertices(const TetMesh& mesh,
                                           const std::vector<MaterialSurface>& surfaces,
                                           size_t vertex_count, int threads = 1);

}  // namespace ddmesh
