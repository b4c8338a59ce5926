// ddmesh: relabeling a new frame's cells from the previous frame (thesis chapter 3.1).
#pragma once

#include <cstdint>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/locate/locator.hpp"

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

// For each new cell, a vertex of the old frame close to its query: the old index of the
// first of its vertices that was already a point of the old frame, -1 when none was.
//   mesh       the new frame's cells
//   old_index  #V for each new point its index in the old frame, -1 for a created point
std::vector<int32_t> near_old_vertices(const TetMesh& mesh, const std::vector<int32_t>& old_index,
                                       int threads);

// For each point of `now`, its index in `before` (matched by id), -1 when it is new.
std::vector<int32_t> old_indices(const PointSet& before, const PointSet& now);

// Labels of the queries: the label of the old cell containing each query, air where none.
//   locator     built over the old frame's mesh
//   old_labels  #C_old labels of the old frame
//   queries     #Q query points
//   near        #Q old vertices near each query (near_old_vertices), or empty
// Adds the locator's work to `counters` (when not null). Runs on `threads` threads (OpenMP);
// the result does not depend on the thread count.
std::vector<Label> relabel(const PointLocator& locator, const std::vector<Label>& old_labels,
                           const std::vector<Vec3>& queries, const std::vector<int32_t>& near,
                           int threads, LocateCounters* counters);

// The relabel step of a frame (thesis chapter 3.1): the label of each new cell from the old
// frame, at its reverse-advected circumcenter.
//   locator   built over old.mesh
//   old       the old frame, labeled
//   points    #V the new frame's points (ids matching old's where they are the same point)
//   previous  #V where each was in the old frame
//   mesh      the new frame's cells
// Returns #C labels; adds the locator's work to `counters`.
std::vector<Label> relabel_cells(const PointLocator& locator, const Frame& old,
                                 const PointSet& points, const std::vector<Vec3>& previous,
                                 const TetMesh& mesh, int threads, LocateCounters& counters);

}  // namespace ddmesh
