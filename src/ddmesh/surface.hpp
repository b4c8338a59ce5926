// ddmesh: the surface of a labeled mesh: faces between cells of different labels.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "ddmesh/mesh.hpp"

namespace ddmesh {

// The surface of one material as an indexed triangle mesh.
//   vertices  #SV frame vertex index of each surface vertex
//   faces     #SF by 3 indices into `vertices`, oriented outwards from the material
struct MaterialSurface {
  Label material = kAir;
  std::vector<uint32_t> vertices;
  std::vector<std::array<uint32_t, 3>> faces;
};

// Surfaces of every non-air material present in the mesh, by increasing material id. A face
// of a material cell is on the surface when the cell across it has another label or there is
// none (the hull counts as air). A face between two materials is in both surfaces, once
// each way round.
std::vector<MaterialSurface> material_surfaces(const TetMesh& mesh);

// Vertex classes of the thesis (chapter 3.1).
enum class VertexClass : uint8_t {
  kAirOnly,  // every incident cell is air
  kBorder,   // on the boundary between two labels (air included; the hull counts as air)
  kFloater,  // inside one object: every incident cell has the same non-air label
};

// Class of each of the #V vertices.
std::vector<VertexClass> classify_vertices(const TetMesh& mesh, size_t vertex_count);

struct MaterialStats {
  double volume = 0;                 // total volume of the material's cells
  double area = 0;                   // total area of its surface faces
  int64_t components = 0;            // connected pieces of its surface (faces sharing edges)
  int64_t euler_characteristic = 0;  // V - E + F of its surface
  bool closed = false;               // every edge of its surface shared by exactly two faces
  Vec3 defect;                       // when not closed: the middle of an edge that is not,
  int64_t defect_faces = 0;          // and how many of the surface's faces share it
  int64_t faces = 0, vertices = 0;
};

// Stats of each material of the mesh, keyed by material id (air not included).
std::map<Label, MaterialStats> material_stats(const std::vector<Vec3>& positions,
                                              const TetMesh& mesh,
                                              const std::vector<MaterialSurface>& surfaces);

}  // namespace ddmesh
