// ddmesh: relabeling a new frame's cells from the previous frame (thesis chapter 3.1).
#pragma once

#include <cstdint>
#include <vector>

#include "ddmesh/locate/locator.hpp"
#include "ddmesh/mesh.hpp"

namespace ddmesh {

// The query point of each new cell (Tychonievich & Jones 2010): its circumcenter minus the
// mean displacement of its four vertices from the previous frame.
//   positions  #V positions of the new frame
//   previous   #V where each point was in the previous frame
//   mesh       the new frame's cells
// Returns #C query points.
std::vector<Vec3> reverse_advected_circumcenters(const std::vector<Vec3>& positions,
                                                 const std::vector<Vec3>& previous,
                                                 const TetMesh& mesh, int threads);

struct RelabelStats {
  uint64_t queries = 0;
  uint64_t inside_tests = 0;  // point-in-tetrahedron tests made by the locator
  uint64_t outside = 0;       // queries that no old cell contains (labeled air)
};

// Labels of the queries: the label of the old cell containing each query, air where none.
//   locator     built over the old frame's mesh
//   old_labels  #C_old labels of the old frame
//   queries     #Q query points
// Runs on `threads` threads (OpenMP); the result does not depend on the thread count.
std::vector<Label> relabel(const PointLocator& locator, const std::vector<Label>& old_labels,
                           const std::vector<Vec3>& queries, int threads, RelabelStats* stats);

}  // namespace ddmesh
