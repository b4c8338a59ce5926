// ddmesh: Delaunay tetrahedralization by Bowyer-Watson insertion into flat arrays.
#pragma once

#include <vector>

#include "ddmesh/core/vec3.hpp"
#include "ddmesh/remesh/delaunay.hpp"

namespace ddmesh {

// The Delaunay tetrahedralization of the positions, as delaunay_tetrahedralize gives it (the
// same cells, arrays and kept points, and the same InputError when the points do not span
// 3D), built without CGAL's triangulation: each point, in CGAL's spatial order, is inserted
// by the Bowyer-Watson step (Bowyer 1981, Watson 1981) straight into the flat arrays.
//   - a walk from the last new cell finds a cell in conflict with the point;
//   - the cells whose circumsphere holds the point (the cavity) are found from it, each
//     tested by the predicates of CGAL's Delaunay_triangulation_3 with its symbolic
//     perturbation (in_perturbed_sphere; in_perturbed_circle where the hull is flat), so the
//     cells depend on the positions alone and equal CGAL's;
//   - the cavity's cells die and each face of its boundary gets a new cell with the point.
// The hull is closed by cells with a vertex at infinity, as in CGAL. Peak memory: the cells,
// their neighbors and a stamp, 36 bytes a cell (CGAL's triangulation: about 90 with its
// vertices), and 8 bytes a point.
Tetrahedralization bowyer_watson_tetrahedralize(const std::vector<Vec3>& positions);

}  // namespace ddmesh
