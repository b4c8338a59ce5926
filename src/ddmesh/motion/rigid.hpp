// ddmesh: a rigid motion (rotation about a moving center + translation) with seeded jitter.
#pragma once

#include <unordered_map>
#include <vector>

#include "ddmesh/motion/motion.hpp"
#include "ddmesh/scene.hpp"

namespace ddmesh {

struct RigidMotionParams {
  Vec3 rotate_deg_per_frame;  // rotation per frame, about x then y then z
  Vec3 translate_per_frame;   // translation per frame
  Vec3 center;                // center of rotation in frame 0; it moves with the translation
  double jitter = 0;          // radius of the random offset from the rigid path (scene units)
  uint64_t seed = 1;
  std::vector<bool> moves_object;  // per scene object: whether its points move
  // The scene's objects (must outlive the motion) and how close to one of them a lattice
  // point may stay; lattice points are left alone when objects is null.
  const std::vector<SceneObject>* objects = nullptr;
  double lattice_clearance = 0;
};

// Frame k's points from frame k-1's: without jitter, p_k = R (p - c_{k-1}) + c_{k-1} + t
// with c_{k-1} = center + (k-1) t, so that p_k = R^k (p_0 - center) + center + k t. With
// jitter, each point sits at a seeded random offset j_k from that rigid path, drawn
// uniformly in the ball of radius `jitter` from a hash of (seed, k, id): the offset is new
// every frame but does not accumulate (frame k undoes j_{k-1} before adding j_k), so the
// surface stays within `jitter` of the rigidly moved solid. Points of objects that do not
// move stay where they are.
//
// Air lattice points never move, but a moving object must not run into them: a lattice
// point closer than lattice_clearance to a moved solid (or inside it) is removed, and comes
// back, with a new id, once the solid has left.
class RigidMotion final : public Motion {
 public:
  explicit RigidMotion(RigidMotionParams params) : p_(std::move(params)) {}
  MovedPoints advance(const Frame& frame, int index) override;

 private:
  Vec3 jitter_offset(int frame, uint64_t id) const;  // j_frame of point id; 0 in frame 0
  // Whether a lattice point at p is clear of every solid as the motion has moved it by frame k.
  bool lattice_point_clear(Vec3 p, int k) const;

  RigidMotionParams p_;
  std::vector<Vec3> lattice_home_;  // the lattice of frame 0, recorded on the first step
  std::unordered_map<uint64_t, size_t> home_slot_;  // position hash -> index in lattice_home_
};

}  // namespace ddmesh
