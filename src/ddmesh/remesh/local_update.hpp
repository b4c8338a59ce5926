// ddmesh: the Delaunay tetrahedralization of a frame's points as an update of the previous
// frame's: only where the old cells stopped being Delaunay is re-triangulated.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/remesh/delaunay.hpp"

namespace ddmesh {

// What a local update did.
struct LocalUpdateStats {
  size_t dead_cells = 0;        // old cells re-triangulated (the cavity, at its largest)
  size_t first_dead_cells = 0;  // the cavity as first found, before it was triangulated
  size_t kept_cells = 0;        // old cells carried over into the new mesh
  size_t new_cells = 0;         // cells of the new mesh
  int rounds = 0;               // local triangulations made (the cavity grown rounds-1 times)
  std::string fallback;         // why a full rebuild is needed, empty when the update succeeded
};

// The old cell containing a point, -1 where no old cell does.
using OldCellOf = std::function<int32_t(Vec3)>;

// The Delaunay tetrahedralization of `positions` made from the previous frame's: the cavity
// (the old cells that lost a vertex, that a moved vertex inverted or made fail the local
// Delaunay test, or whose circumsphere holds an inserted point) is triangulated anew by CGAL
// and spliced with the other cells, the cavity grown until every face of the result is
// locally Delaunay (CGAL's perturbed test). A triangulation of the convex hull whose faces are
// all locally Delaunay is the Delaunay triangulation, and CGAL's perturbed one is unique: the
// result is array for array delaunay_tetrahedralize(positions).
//   old_positions  #V_old the previous frame's points
//   old_mesh       the Delaunay tetrahedralization of old_positions (cells, neighbors)
//   positions      #V this frame's points
//   old_index      #V each point's index in old_positions, -1 for an inserted point; an old
//                  point no index names is removed
//   old_cell_of    the old cell containing a point, -1 outside every old cell (a point locator
//                  built over old_positions and old_mesh: locate/locator.hpp's cell_finder)
//   max_dead_share the cavity's largest share of the old cells before its first triangulation,
//                  beyond which the update gives up; twice that share after it
//   threads        OpenMP threads of the search for changed cells and of the splice (the
//                  result does not depend on them)
// Returns nullopt, with stats.fallback saying why, where a full rebuild is needed: the convex
// hull changed, two points coincide, the cavity grew beyond its largest share, or an inserted
// point was not located.
std::optional<Tetrahedralization> local_delaunay_update(
    const std::vector<Vec3>& old_positions, const TetMesh& old_mesh,
    const std::vector<Vec3>& positions, const std::vector<int32_t>& old_index,
    const OldCellOf& old_cell_of, double max_dead_share, LocalUpdateStats& stats, int threads = 1);

}  // namespace ddmesh
