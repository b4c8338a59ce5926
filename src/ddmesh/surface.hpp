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
  int64_t pinched_vertices = 0;      // vertices where its faces meet in two or more fans
  Vec3 defect;                       // when not closed: the middle of an edge that is not,
  int64_t defect_faces = 0;          // and how many of the surface's faces share it
  int64_t faces = 0, vertices = 0;

  // A closed surface without pinched vertices: a 2-manifold.
  bool manifold() const { return closed && pinched_vertices == 0; }
};

// Stats of each material of the mesh, keyed by material id (air not included).
std::map<Label, MaterialStats> material_stats(const std::vector<Vec3>& positions,
                                              const TetMesh& mesh,
                                              const std::vector<MaterialSurface>& surfaces);

// Where relabeling leaves the cells of one material meeting around a mesh edge in two or more
// separate fans (a surface edge shared by 4, 6, ... faces: the surface is not a manifold
// there), relabels the cheapest run of cells around that edge, by volume: either a run of
// other cells between two fans becomes the material, or a fan takes the label of the cell
// before it, whichever changes less volume; no cell is relabeled twice. Repeats while edges
// are left, at most `max_rounds` times. Returns the number of cells relabeled.
//   positions  #V positions
//   mesh       labeled cells with neighbors; labels are changed in place
size_t repair_nonmanifold_edges(const std::vector<Vec3>& positions, TetMesh& mesh,
                                int max_rounds = 8);

// Where a material's surface pinches at a vertex (its faces there form two or more fans: two
// parts touching at a point, or a tunnel closing to one), relabels the piece of the vertex's
// star of least volume, where the star's cells are in pieces joined across the faces at the
// vertex when both are the material or both are not: a piece of the material takes the label
// across from it, any other piece the material. No cell is relabeled twice; vertices of the
// hull are left alone. Repeats while vertices are left, at most `max_rounds` times. Returns
// the number of cells relabeled.
size_t repair_pinched_vertices(const std::vector<Vec3>& positions, TetMesh& mesh,
                               int max_rounds = 8);

// Both repairs: edges, then vertices, then edges again where mending a vertex broke one.
size_t repair_surface(const std::vector<Vec3>& positions, TetMesh& mesh);

// Discrete differential geometry of a surface at its vertices (Meyer, Desbrun, Schroeder &
// Barr 2003): the mean curvature normal K(x_i) = 1/(2 A_i) sum_j (cot a_ij + cot b_ij)(x_i - x_j)
// over the one-ring, with A_i the vertex's mixed Voronoi area.
//   positions  #V frame positions
//   surface    a material surface (faces oriented outwards)
// Returns, per surface vertex (#SV):
//   normal     unit area-weighted outward normal
//   mean       mean curvature H = K.n / 2, positive where the material is convex (1/r on a
//              sphere of radius r)
//   area       mixed area A_i
struct VertexCurvature {
  std::vector<Vec3> normal;
  std::vector<double> mean;
  std::vector<double> area;
};
VertexCurvature vertex_curvature(const std::vector<Vec3>& positions,
                                 const MaterialSurface& surface);

}  // namespace ddmesh
