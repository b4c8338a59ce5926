// ddmesh: the common interface of point locators over a frame's tetrahedral mesh.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

// Finds the cell of a tetrahedral mesh that contains a query point. Every locator answers
// with the same cell: the unique cell containing the point, points on faces, edges and
// vertices decided by the symbolic perturbation of tetrahedron_contains (geometry.hpp).
// Work counted by a locator, added to by each locate() call.
struct LocateCounters {
  uint64_t inside_tests = 0;  // point-in-tetrahedron tests (a walk counts each cell it visits)
  uint64_t walk_steps = 0;    // moves from a cell to a neighbor, for walking locators
  uint64_t outside = 0;       // label_all: queries that no cell contains (labeled air)
  uint64_t by_region = 0;     // label_all: queries labeled without locating their cell

  LocateCounters& operator+=(const LocateCounters& o) {
    inside_tests += o.inside_tests;
    walk_steps += o.walk_steps;
    outside += o.outside;
    by_region += o.by_region;
    return *this;
  }
};

class PointLocator {
 public:
  virtual ~PointLocator() = default;

  // Index the mesh on `threads` threads (at least 1); the index does not depend on their
  // number. positions and mesh must outlive the locator (it keeps references).
  virtual void build(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads) = 0;

  // Index of the cell containing q, or -1 when q is outside every cell. near_vertex is a
  // vertex of the mesh close to q, or -1: relabeling passes a vertex of the query's new cell
  // that was already a point of the old frame (the Lagrangian correspondence); locators
  // that cannot use it ignore it. Safe to call from several threads at once after build().
  virtual int32_t locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const = 0;

  // locate() for every query, on `threads` threads: cells[i] answers queries[i], near[i]
  // being its near vertex (near may be empty). A locator may interleave the queries'
  // work; the cells do not depend on the order nor on the thread count.
  virtual std::vector<int32_t> locate_all(const std::vector<Vec3>& queries,
                                          const std::vector<int32_t>& near, int threads,
                                          LocateCounters& counters) const;

  // The label of the cell containing each query, old_labels[cell], or kAir where no cell does
  // (counted in counters.outside), on `threads` threads. old_labels are the labels of the
  // mesh given to build(). The default locates every query's cell (locate_all); a locator
  // may know a query's label without finding its cell (counted in counters.by_region), the
  // label being the same.
  virtual std::vector<Label> label_all(const std::vector<Vec3>& queries,
                                       const std::vector<int32_t>& near,
                                       const std::vector<Label>& old_labels, int threads,
                                       LocateCounters& counters) const;

  // Bytes held by the locator's own index (not counting the mesh).
  virtual size_t memory_bytes() const = 0;

  // Whether locate() uses near_vertex (otherwise relabeling need not compute it).
  virtual bool uses_near_vertex() const { return false; }
};

// locator.locate(q, -1, ·) as a function of q: the old cell of a point, for the local update
// (remesh/local_update.hpp). The locator must outlive it.
inline std::function<int32_t(Vec3)> cell_finder(const PointLocator& locator) {
  return [&locator](Vec3 q) {
    LocateCounters counters;
    return locator.locate(q, -1, counters);
  };
}

// Throws InputError, naming `what`, when a locator's index would take `bytes`, more than
// half of this machine's memory: checked before allocating.
void check_locator_memory(double bytes, const std::string& what);

// Names accepted by make_locator, for the command line's --locator.
std::vector<std::string> locator_names();

// A new locator by name; throws InputError for an unknown name.
//   cgal   CGAL's Delaunay hierarchy, the Tychonievich & Jones baseline
//   grid   the thesis' compact uniform grid, literal
//   grid+  the compact grid made fast
//   walk   jump and walk: a visibility walk from a seed grid's cell
//   walk-lagrange  a visibility walk from a cell of the query cell's old vertex
//   region a grid whose cells inside one material region hold its label; walks elsewhere
//   brute  every cell tested, the oracle
// grid_density is the grids' rho (M = rho N grid cells for N mesh cells); 0 picks each
// one's default: 1 for grid (the thesis), 1.5 for grid+, 1/8 for the walks' seed grid, 2 for
// region; a negative or non-finite density throws InputError.
std::unique_ptr<PointLocator> make_locator(const std::string& name, double grid_density = 0);

}  // namespace ddmesh
