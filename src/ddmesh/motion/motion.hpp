// ddmesh: motions, the user-defined function of the thesis that moves a frame's points.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "ddmesh/mesh.hpp"

namespace ddmesh {

struct Scene;

// Id a motion gives to a point it creates; the frame loop replaces it with a fresh id.
constexpr uint64_t kNewId = UINT64_MAX;

// What a motion returns: the next frame's points, each with where it was in the previous
// frame (for a created point, where it was born). All arrays have #V' entries.
struct MovedPoints {
  PointSet points;             // ids are those of the previous frame, or kNewId
  std::vector<Vec3> previous;  // #V' positions in the previous frame
};

class Motion {
 public:
  virtual ~Motion() = default;
  // Moves the points of `frame` (the labeled frame index - 1) to those of frame `index`.
  // It may drop points and add new ones.
  virtual MovedPoints advance(const Frame& frame, int index) = 0;
};

// The scene's motion from its JSON ("type": "rigid" | "jitter"); throws InputError naming
// the key when the JSON is wrong. `origin` names the scene file in messages. The motion
// keeps a reference to the scene's objects: the scene must outlive it.
std::unique_ptr<Motion> make_motion(const Scene& scene, const std::string& origin);

}  // namespace ddmesh
