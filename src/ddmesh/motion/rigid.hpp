// ddmesh: a rigid motion (rotation about a moving center + translation) with seeded jitter.
#pragma once

#include <vector>

#include "ddmesh/motion/motion.hpp"
#include "ddmesh/scene/scene.hpp"

namespace ddmesh {

struct RigidMotionParams {
  Vec3 rotate_deg_per_frame;  // rotation per frame, about x then y then z
  Vec3 translate_per_frame;   // translation per frame
  Vec3 center;                // center of rotation in frame 0; it moves with the translation
  double jitter = 0;          // radius of the random offset from the rigid path (scene units)
  uint64_t seed = 1;
  std::vector<bool> moves_object;  // per scene object: whether its points move
};

// Frame k's points from frame k-1's: without jitter, p_k = R (p - c_{k-1}) + c_{k-1} + t
// with c_{k-1} = center + (k-1) t, so that p_k = R^k (p_0 - center) + center + k t. With
// jitter, each point sits at a seeded random offset j_k from that rigid path, drawn
// uniformly in the ball of radius `jitter` from a hash of (seed, k, id): the offset is new
// every frame but does not accumulate (frame k undoes j_{k-1} before adding j_k), so the
// surface stays within `jitter` of the rigidly moved solid. Points of objects that do not
// move, and air lattice points, stay where they are (the frame loop's Resampler takes
// lattice points out of a moving object's way).
class RigidMotion final : public Motion {
 public:
  explicit RigidMotion(RigidMotionParams params) : p_(std::move(params)) {}
  MovedPoints advance(const MotionInput& input) override;

 private:
  Vec3 jitter_offset(int frame, uint64_t id) const;  // j_frame of point id; 0 in frame 0

  RigidMotionParams p_;
};

// The "rigid" motion ("jitter" when jitter_only: no rigid part) from the scene's motion JSON.
std::unique_ptr<Motion> make_rigid_motion(const Scene& scene, const JsonReader& r,
                                          bool jitter_only);

}  // namespace ddmesh
