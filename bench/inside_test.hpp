// ddmesh: the inside test of mesh solids, timed against the tests it replaced (`ddmesh bench
// inside`).
#pragma once

#include <string>
#include <vector>

namespace ddmesh {

struct InsideBenchOptions {
  std::vector<std::string> meshes;  // mesh files
  double spacing = 0.01;            // the spacing, a share of the mesh's largest side
  int repeat = 3;                   // runs of each test; the median is reported
};

// For each mesh: frame 0 at the spacing (darts), and the circumcenters of its cells as queries
// (those that label frame 0); then, R times each, interleaved, the seconds a query of the
// mesh solid's inside test (WindingNumber) and of the tests before it: CGAL's
// Side_of_triangle_mesh over an AABB tree (closed meshes free of self-intersections) and the
// exact crossing test over an AABB tree (self-intersecting ones; winding_numbers), with the
// points where their insides differ.
int bench_inside(const InsideBenchOptions& options);

}  // namespace ddmesh
