// ddmesh: the splice of the local update (remesh/local_update.hpp): the old mesh's kept cells
// and the cavity's new cells joined into one mesh in canonical order. Pure array work.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/remesh/delaunay.hpp"

namespace ddmesh {

// The cavity's new cells, over this frame's points, with their neighbors as references: a kept
// old cell c as c, the cavity's cell k as -2 - k, the hull as -1.
struct CavityCells {
  std::vector<std::array<uint32_t, 4>> cells;
  std::vector<std::array<int32_t, 4>> refs;
};

// A kept old cell's face on the cavity's boundary, and the cavity's cell beyond it.
struct CavityLink {
  int32_t kept;    // the old cell
  int8_t face;     // the face's index in it
  int32_t cavity;  // the cavity cell's index in CavityCells
};

// The kept cells (the old cells not dead, mapped to this frame's points) and the cavity's, in
// canonical order (canonicalize), with their neighbors. The old mesh is canonical and the old
// points keep their order, so the kept cells stay canonically rotated and sorted: only the
// cavity's cells are rotated and sorted, then merged with them. Should the old mesh not be
// canonical, the whole mesh is canonicalized instead.
//   old_mesh   the previous frame's mesh
//   new_index  #V_old each old point's index now (no dead cell's vertex needs one)
//   points     this frame's number of points
//   dead       #C_old whether the old cell is in the cavity; dead_list: those cells
//   threads    OpenMP threads of the kept cells' placing (the result does not depend on them)
// Returns the mesh (`kept` every point), out.parts' splice and canonical timed.
Tetrahedralization splice_cavity(const TetMesh& old_mesh, const std::vector<int32_t>& new_index,
                                 size_t points, const std::vector<uint8_t>& dead,
                                 const std::vector<int32_t>& dead_list, CavityCells cavity,
                                 const std::vector<CavityLink>& links, int threads);

}  // namespace ddmesh
