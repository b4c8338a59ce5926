// ddmesh: what is wrong with a frame-0 surface: the warnings a run gives before it starts.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/scene/scene.hpp"
#include "ddmesh/surface/extraction.hpp"
#include "ddmesh/surface/statistics.hpp"

namespace ddmesh {

// One line for each material whose frame-0 surface is not faithful to its objects: not
// closed (with where), of another Euler characteristic than its only object's (with a sample
// the broken part left off), or pinched at vertices; each says what to change.
//   frame, surfaces, stats  frame 0, its material surfaces and their statistics
std::vector<std::string> initial_frame_warnings(const Scene& scene, const Frame& frame,
                                                const std::vector<MaterialSurface>& surfaces,
                                                const std::map<Label, MaterialStats>& stats);

}  // namespace ddmesh
