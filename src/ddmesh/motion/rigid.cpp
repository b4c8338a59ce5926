#include "ddmesh/motion/rigid.hpp"

#include "ddmesh/core/random.hpp"

namespace ddmesh {

namespace {

// A point drawn uniformly in the unit ball by rejection, from a hash of (seed, frame, id).
Vec3 ball_point(uint64_t seed, uint64_t frame, uint64_t id) {
  for (uint64_t attempt = 0;; ++attempt) {
    const uint64_t key = mix64(seed ^ (frame << 32)) ^ attempt;
    const Vec3 p{2 * hash_uniform(key, id, 0) - 1, 2 * hash_uniform(key, id, 1) - 1,
                 2 * hash_uniform(key, id, 2) - 1};
    if (dot(p, p) <= 1) return p;
  }
}

}  // namespace

Vec3 RigidMotion::jitter_offset(int frame, uint64_t id) const {
  if (p_.jitter <= 0 || frame <= 0) return {};
  return p_.jitter * ball_point(p_.seed, uint64_t(frame), id);
}

MovedPoints RigidMotion::advance(const MotionInput& input) {
  const PointSet& in = input.frame.points;
  const int index = input.index;
  const Rotation rotation(p_.rotate_deg_per_frame);
  const Vec3 c = p_.center + double(index - 1) * p_.translate_per_frame;
  MovedPoints out;
  for (size_t v = 0; v < in.size(); ++v) {
    Vec3 p = in.positions[v];
    const int32_t o = in.object[v];
    if (!(in.flags[v] & kLatticePoint) && o >= 0 && size_t(o) < p_.moves_object.size() &&
        p_.moves_object[o]) {
      // Undo the previous frame's jitter, move rigidly, add this frame's.
      p -= jitter_offset(index - 1, in.ids[v]);
      p = rotation.apply(p - c) + c + p_.translate_per_frame + jitter_offset(index, in.ids[v]);
    }
    keep_point(out, in, v, p);
  }
  return out;
}

std::unique_ptr<Motion> make_rigid_motion(const Scene& scene, const JsonReader& r,
                                          bool jitter_only) {
  RigidMotionParams p;
  if (jitter_only) {
    r.only_keys({"type", "jitter", "objects"});
  } else {
    r.only_keys(
        {"type", "rotate_deg_per_frame", "translate_per_frame", "center", "jitter", "objects"});
    p.rotate_deg_per_frame = r.vec3("rotate_deg_per_frame", {});
    p.translate_per_frame = r.vec3("translate_per_frame", {});
    p.center = r.vec3("center", {});
  }
  const double jitter = r.number("jitter", 0.0);
  if (jitter < 0 || jitter > 0.5)
    r.fail("jitter", "must be in [0, 0.5] (units of spacing; more would tangle the mesh)");
  p.jitter = jitter * scene.spacing;
  p.seed = scene.seed;
  p.moves_object.assign(scene.objects.size(), !r.has("objects"));
  if (r.has("objects")) {
    const auto& list = r.at("objects");
    if (!list.is_array()) r.fail("objects", "must be an array of object indices");
    for (const auto& i : list) {
      if (!i.is_number_integer() || i.get<int64_t>() < 0 ||
          i.get<int64_t>() >= int64_t(scene.objects.size()))
        r.fail("objects", "entry " + i.dump() + " is not an index into the scene's objects");
      p.moves_object[i.get<size_t>()] = true;
    }
  }
  return std::make_unique<RigidMotion>(std::move(p));
}

}  // namespace ddmesh
