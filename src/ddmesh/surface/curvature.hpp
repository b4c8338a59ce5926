// ddmesh: discrete curvature of a material surface at its vertices.
#pragma once

#include <vector>

#include "ddmesh/core/vec3.hpp"
#include "ddmesh/surface/extraction.hpp"

namespace ddmesh {

// Discrete differential geometry of a surface at its vertices (Meyer, Desbrun, Schroeder &
// Barr 2003): the mean curvature normal K(x_i) = 1/(2 A_i) sum_j (cot a_ij + cot b_ij)(x_i - x_j)
// over the one-ring, with A_i the vertex's mixed Voronoi area.
//   positions  #V frame positions
//   surface    a material surface (faces oriented outwards)
//   threads    the threads that add the faces' terms (the same bits on any number)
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
VertexCurvature vertex_curvature(const std::vector<Vec3>& positions, const MaterialSurface& surface,
                                 int threads = 1);

}  // namespace ddmesh
