// ddmesh: what a frame measures of each material: volume, area, and the topology of its
// surface (components, Euler characteristic, closedness, pinches).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/surface/extraction.hpp"

namespace ddmesh {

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
  int64_t largest_piece_faces = 0, smallest_piece_faces = 0;  // faces of its largest and
                                                              // smallest component
  double crease_p99_deg = 0;  // 99th percentile of the angle between the normals of the two
                              // faces of an edge (a roughness measure where the curvature is
                              // known: curvature times edge length on a smooth surface)
  // With material_stats' at_edge (an exact shape's sharp edges): the same over the edges whose
  // midpoints are not at them, and the share of the edges of two faces that are.
  double smooth_crease_p99_deg = 0;
  double edge_share = 0;

  // A closed surface without pinched vertices: a 2-manifold.
  bool manifold() const { return closed && pinched_vertices == 0; }
};

// Stats of each material of the mesh, keyed by material id (air not included).
//   positions  #V frame positions
//   mesh       labeled cells
//   surfaces   material_surfaces(mesh)
//   at_edge    whether a point is at a sharp edge of the shape the surface should be, or empty
//   threads    the threads of its loops (the same stats on any number: sums are added in chunks
//              of a fixed length, in order)
std::map<Label, MaterialStats> material_stats(const std::vector<Vec3>& positions,
                                              const TetMesh& mesh,
                                              const std::vector<MaterialSurface>& surfaces,
                                              const std::function<bool(Vec3)>& at_edge = {},
                                              int threads = 1);

}  // namespace ddmesh
