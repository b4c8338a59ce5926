// ddmesh: binary PLY triangle meshes with per-vertex colors and a per-face material.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

//   vertices    #V positions
//   colors      #V RGB colors
//   faces       #F by 3 vertex indices
//   materials   #F material label of each face
//   normals     #V unit normals, or none
//   ids         #V stable point ids (PointSet::ids), or none
//   velocities  #V velocities (scene units a second), or none
struct ColoredTriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint8_t, 3>> colors;
  std::vector<std::array<uint32_t, 3>> faces;
  std::vector<Label> materials;
  std::vector<Vec3> normals;
  std::vector<uint64_t> ids;
  std::vector<Vec3> velocities;
};

// The mesh as a binary little-endian PLY: vertex x, y, z (float), nx, ny, nz (float, when
// the mesh has normals), red, green, blue (uchar), material (int), id (uint, when it has ids),
// vx, vy, vz (float, when it has velocities); face vertex_indices (uchar count, int indices)
// and nothing else. Readers that do not know a property skip it: VTK's vtkPLYReader reads
// the normals and colors, meshio every property as point data, Blender 3.4's importer the
// positions and colors. Throws std::logic_error on an id of more than 32 bits.
// The material is a vertex property, the material of the faces on the vertex: meshio 7's
// binary PLY reader reads a face element of one list only (it takes any other face property
// as a single value, which breaks its walk of the lists), and VTK's vtkPLYReader and
// Blender's importer drop extra face properties anyway. Every vertex of a mesh from
// surface_mesh() is on one material's faces (a point on two materials' surfaces is repeated),
// so a face's material is that of any of its vertices. Throws std::logic_error when a vertex is
// on faces of two materials; a vertex on no face gets material 0.
std::string encode_ply(const ColoredTriangleMesh& mesh, const std::string& comment);

// The mesh as Wavefront OBJ text: `v x y z r g b` (colors in [0, 1], an extension Blender,
// MeshLab and ParaView read), `vn` normals when the mesh has them (faces `f a//a ...`), one
// group `material_N` of faces per material. OBJ has no place for ids and velocities.
std::string encode_obj(const ColoredTriangleMesh& mesh, const std::string& comment);

// Writes encode_ply's bytes atomically.
void write_ply(const std::string& path, const ColoredTriangleMesh& mesh,
               const std::string& comment);

}  // namespace ddmesh
