// ddmesh: whether a frame-0 surface is faithful to the solids it samples: closed, a manifold,
// and of each solid's Euler characteristic.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/scene/scene.hpp"
#include "ddmesh/surface/extraction.hpp"
#include "ddmesh/surface/statistics.hpp"

namespace ddmesh {

// Why the frame-0 surface of object `object`'s material is not faithful to the object, or ""
// when it is: not closed (with where), pinched at vertices, or, when the object is its
// material's only one, of another Euler characteristic than its solid's (with a sample of the
// object left off the surface, where a part too thin for the spacing broke). A solid whose
// Euler characteristic is unknown (a self-intersecting mesh) is only checked for the first two.
//   frame, surfaces, stats  frame 0, its material surfaces and their statistics
std::string unfaithful_reason(const Scene& scene, const Frame& frame,
                              const std::vector<MaterialSurface>& surfaces,
                              const std::map<Label, MaterialStats>& stats, size_t object);

// The samples of object `object` that are not on its material's labeled surface, when that
// surface is not faithful (not closed, or not the object's Euler characteristic) and the
// object is its material's only one, leaving out samples with the solid on all sides (on a
// face of a self-intersecting mesh inside another part of it): where a part too thin for the
// spacing broke. Empty otherwise.
std::vector<Vec3> unfaithful_samples(const Scene& scene, const Frame& frame,
                                     const std::vector<MaterialSurface>& surfaces,
                                     const std::map<Label, MaterialStats>& stats, size_t object);

// "(x, y, z)" with 4 significant digits.
std::string point_text(Vec3 p);

}  // namespace ddmesh
