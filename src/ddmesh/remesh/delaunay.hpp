// ddmesh: Delaunay tetrahedralization of a point set (the only user of CGAL's triangulation).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

// Where a remesh's time went, in seconds.
struct RemeshParts {
  double cavity = 0;       // local update: finding the cells that changed and growing the cavity
  double triangulate = 0;  // CGAL's insertion: of every point, or of the cavity's points
  double splice = 0;       // the flat arrays: read out of CGAL, or the kept and new cells joined
  double canonical = 0;    // canonicalize
  double total() const { return cavity + triangulate + splice + canonical; }
  RemeshParts& operator+=(const RemeshParts& o) {
    cavity += o.cavity, triangulate += o.triangulate, splice += o.splice, canonical += o.canonical;
    return *this;
  }
};

struct Tetrahedralization {
  TetMesh mesh;                // cells index the kept points, in the order of `kept`
  std::vector<uint32_t> kept;  // indices of the input points that are vertices, increasing;
                               // a point equal to an earlier one is merged into it and left out
  RemeshParts parts;           // how long each part of making it took
};

// Delaunay tetrahedralization of the positions (CGAL Delaunay_triangulation_3 over
// Exact_predicates_inexact_constructions_kernel, its symbolic perturbation breaking the ties of
// cospherical points, so the cells depend on the positions alone). Only finite cells are
// returned, positively oriented, with their face neighbors, in canonical order (canonicalize:
// numbered by their lowest vertex, so that with spatially ordered points, cells close in space
// are close in memory, which makes every locator's walks and lookups cheaper): the arrays do
// not depend on the insertion order or the thread count. Of points with equal coordinates the
// lowest index is kept. Labels are left empty. With
// keep_triangulation, the triangulation is built with CGAL's Delaunay hierarchy (Fast_location) and
// kept in mesh.triangulation, its vertex and cell infos holding the mesh's indices. Throws
// InputError when the points do not span 3D (fewer than 4 points, or all coplanar).
Tetrahedralization delaunay_tetrahedralize(const std::vector<Vec3>& positions,
                                           bool keep_triangulation = false);

// The same with CGAL's parallel insertion (Parallel_tag) on `threads` TBB threads and a
// lock grid of lock_grid^3 cells over the points' bounding box: the same arrays as
// delaunay_tetrahedralize. Throws std::runtime_error when ddmesh was built without TBB.
Tetrahedralization delaunay_tetrahedralize_parallel(const std::vector<Vec3>& positions, int threads,
                                                    int lock_grid = 50);

// A frame's tetrahedralization (frame 0's, a resume's and a rebuild's), the same arrays every
// way: with keep_triangulation, delaunay_tetrahedralize's with CGAL's hierarchy (the cgal
// locator's); else bowyer_watson_tetrahedralize's flat arrays, or on more threads CGAL's
// parallel insertion where its triangulation fits in memory.
Tetrahedralization frame_tetrahedralization(const std::vector<Vec3>& positions,
                                            bool keep_triangulation, int threads);

// A Delaunay tetrahedralization that grows by insertion (CGAL's, as delaunay_tetrahedralize's,
// so the same points give the same cells whatever the order and the batches they came in):
// the local update's cavity, its points added round by round as the cavity grows.
class GrowingDelaunay {
 public:
  GrowingDelaunay();
  ~GrowingDelaunay();
  // Inserts points[first..], point k with id k. Returns false when one of them coincides
  // with a point already there.
  bool insert(const std::vector<Vec3>& points, size_t first);
  // Whether the points span 3D.
  bool is_3d() const;
  // The finite cells, positively oriented, vertices as ids, with their face neighbors (-1
  // across the hull), in no particular order; labels left empty.
  void cells(TetMesh& out);
  // Inserts points[first..] (as insert) into the triangulation whose cells `mesh` holds (as
  // cells() or an earlier update left it) and updates it in place, in time of the cells that
  // changed plus a pass over the vertices and one over the cells: the slots of the cells that
  // died go to the new ones, more are appended, and should fewer be needed the last cells move
  // down into the rest; the neighbors across a placed cell's faces are set on both sides.
  // `placed` gets the slots whose cell is new or moved. Returns false as insert does; the
  // triangulation and `mesh` are then of no further use.
  bool update(const std::vector<Vec3>& points, size_t first, TetMesh& mesh,
              std::vector<int32_t>& placed);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ddmesh
