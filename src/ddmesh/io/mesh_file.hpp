// ddmesh: reading a polygon mesh file (OFF, OBJ, STL or PLY) as a polygon soup, refusing files
// that CGAL's readers would misread or crash on, and soups that are not well formed.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ddmesh/core/vec3.hpp"

namespace ddmesh {

// A polygon soup as a mesh file holds it:
//   points    #V vertex positions
//   polygons  #F lists of at least 3 indices into points
struct PolygonSoup {
  std::vector<Vec3> points;
  std::vector<std::vector<std::size_t>> polygons;
};

// Reads the file at `path` into `soup`. Returns "" when the soup is well formed (a regular
// file in a format CGAL reads, non-empty, finite coordinates, faces of at least 3 existing
// vertices), else what is wrong, without the path (e.g. "face 3 refers to vertex 9, which does
// not exist (8 vertices)"). OFF files and PLY headers are checked by ddmesh before CGAL reads
// them (see mesh_file.cpp). Never throws for a bad file.
std::string read_polygon_soup(const std::string& path, PolygonSoup& soup);

// The soup with coincident points (equal coordinates) made one, the first of them (as STL
// files, and OBJ files split at texture seams, repeat them), a polygon's repeated consecutive
// indices made one, and polygons left with fewer than 3 vertices dropped. Returns how many
// points were merged away; unreferenced points are kept.
size_t merge_coincident_points(PolygonSoup& soup);

}  // namespace ddmesh
