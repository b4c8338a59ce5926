// ddmesh: colliding objects (thesis chapter 4.2): objects move toward and through each other
// at prescribed velocities; no physics, no collision response.
#pragma once

#include <vector>

#include "ddmesh/motion/motion.hpp"
#include "ddmesh/scene.hpp"

namespace ddmesh {

struct CollisionParams {
  std::vector<Vec3> velocities;  // per scene object, scene units a frame
  size_t resolve = 1;            // the object whose velocity shared points take
  const std::vector<SceneObject>* objects = nullptr;  // the scene's, outliving the motion
};

// Each object's points move by its velocity a frame. A point of object a that lies inside
// another object b, as b has moved so far (its solid translated by b's velocity times the
// frame), becomes shared (kShared, for good); shared points move with object `resolve`.
// Lattice points stay.
class CollisionMotion final : public Motion {
 public:
  explicit CollisionMotion(CollisionParams params) : p_(std::move(params)) {}
  MovedPoints advance(const MotionInput& input) override;

 private:
  CollisionParams p_;
};

// The "collision" motion from the scene's motion JSON.
std::unique_ptr<Motion> make_collision_motion(const Scene& scene, const JsonReader& r);

}  // namespace ddmesh
