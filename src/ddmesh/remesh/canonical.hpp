// ddmesh: the canonical form of a tetrahedral mesh's arrays, which depends only on its cells
// as vertex sets: how the triangulation was built (insertion order, threads, a full rebuild or
// a local update) does not show in the arrays.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

// Each cell's vertices rotated to canonical form, keeping its orientation: the lowest vertex
// first, the second lowest second, the other two in the order the orientation gives
// (an even permutation of the input). The neighbors are permuted with the vertices.
//   cell       4 vertex indices
//   neighbors  4 cells opposite them
void canonical_rotation(std::array<uint32_t, 4>& cell, std::array<int32_t, 4>& neighbors);

// A canonically rotated cell's vertices sorted, the key of the canonical order: only its
// last two may be out of order.
inline std::array<uint32_t, 4> sorted_tuple(const std::array<uint32_t, 4>& c) {
  return {c[0], c[1], std::min(c[2], c[3]), std::max(c[2], c[3])};
}

// Puts a mesh's cells in canonical order, in place: each cell rotated (canonical_rotation),
// the cells sorted by their sorted vertex tuples (so numbered by their lowest vertex first:
// with spatially ordered points, cells close in space are close in memory), and the neighbors
// renumbered to match. Labels must be empty.
//   mesh      #C cells and neighbors, over vertices 0 .. vertices-1
//   vertices  #V the number of vertices
// Returns #C the new index of each cell.
std::vector<int32_t> canonicalize(TetMesh& mesh, size_t vertices);

}  // namespace ddmesh
