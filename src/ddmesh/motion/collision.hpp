// ddmesh: colliding objects (thesis chapter 4.2): objects move toward and through each other
// at prescribed velocities; no physics, no collision response.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "ddmesh/motion/motion.hpp"
#include "ddmesh/scene/scene.hpp"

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

// The "collision" motion's parameters from the scene's motion JSON (InputError if bad).
CollisionParams collision_params(const Scene& scene, const JsonReader& r);

// The "collision" motion from the scene's motion JSON.
std::unique_ptr<Motion> make_collision_motion(const Scene& scene, const JsonReader& r);

// The shape a collision of two objects of one material has at frame t, exactly (the motion's
// own rule, continuous in space, its frames as they are). The resolving object R moves
// rigidly; the other, O, moves rigidly too, but for the material that has entered R, which
// has moved with R since: a point a of O is captured at step s + 1 when a + s d lies in R,
// d = v_O - v_R. So with S_t the union of R - s d over s = 0 .. t-1 (R swept across O):
//   O(t) = (O \ S_t) + t v_O,  R(t) = R + t v_R,  the shape O(t) u R(t).
// Its sharp edges are where O's surface meets S_t's (the bite R leaves) and where O(t)'s
// meets R(t)'s (while they overlap): a tracker true to the motion has them too.
class CollisionShape {
 public:
  // InputError unless the scene's motion is a collision of two objects of one material.
  CollisionShape(const Scene& scene, int64_t frame);

  double signed_distance(Vec3 p) const;  // min(max(d_O, -d_S), d_R): exact off the edges
  // Whether p lies within r of the shape's surface and within r of two of its parts' surfaces
  // that meet there (one of its sharp edges).
  bool at_edge(Vec3 p, double r) const;
  // The volume, from one point in each cell of a grid of the given size over the shape's box,
  // at a seeded random place in it (unbiased, where a cell's centre is not).
  double volume(double cell) const;

 private:
  struct Parts {
    double o, swept, r;  // signed distances from O, S_t and R(t)
    double remnant() const { return std::max(o, -swept); }
    double shape() const { return std::min(remnant(), r); }
  };
  Parts parts(Vec3 p) const;

  const Solid* o_;
  const Solid* r_;
  Vec3 v_o_, v_r_;
  int64_t frame_;
};

}  // namespace ddmesh
