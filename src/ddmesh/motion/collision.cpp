#include "ddmesh/motion/collision.hpp"

namespace ddmesh {

MovedPoints CollisionMotion::advance(const MotionInput& input) {
  const PointSet& in = input.frame.points;
  const double moved_frames = double(input.index - 1);  // the input frame's index
  const auto& objects = *p_.objects;
  MovedPoints out;
  for (size_t v = 0; v < in.size(); ++v) {
    const int32_t o = in.object[v];
    if ((in.flags[v] & kLatticePoint) || o < 0) {
      keep_point(out, in, v, in.positions[v]);
      continue;
    }
    const Vec3 p = in.positions[v];
    uint8_t flags = in.flags[v];
    for (size_t b = 0; b < objects.size() && !(flags & kShared); ++b)
      if (b != size_t(o) && objects[b].solid->contains(p - moved_frames * p_.velocities[b]))
        flags |= kShared;
    const Vec3 velocity = p_.velocities[flags & kShared ? p_.resolve : size_t(o)];
    out.points.push_back(p + velocity, in.ids[v], o, flags, in.durability[v]);
    out.previous.push_back(p);
  }
  return out;
}

std::unique_ptr<Motion> make_collision_motion(const Scene& scene, const JsonReader& r) {
  r.only_keys({"type", "resolve", "velocities"});
  CollisionParams p;
  p.objects = &scene.objects;
  const auto& v = r.at("velocities");
  if (!v.is_array() || v.size() != scene.objects.size())
    r.fail("velocities", "must be an array of one [x, y, z] a frame per object (" +
                             std::to_string(scene.objects.size()) + ")");
  for (size_t i = 0; i < v.size(); ++i) {
    const auto& u = v[i];
    const bool ok =
        u.is_array() && u.size() == 3 && u[0].is_number() && u[1].is_number() && u[2].is_number();
    const Vec3 velocity =
        ok ? Vec3{u[0].get<double>(), u[1].get<double>(), u[2].get<double>()} : Vec3{};
    if (!ok || !is_finite(velocity))
      r.fail("velocities", "entry " + std::to_string(i) + " must be [x, y, z], got " + u.dump());
    // Faster than half a spacing a frame, reverse advection loses track of the surface.
    if (norm(velocity) > 0.5 * scene.spacing)
      r.fail("velocities", "entry " + std::to_string(i) + " moves more than half a spacing (" +
                               std::to_string(0.5 * scene.spacing) + ") a frame");
    p.velocities.push_back(velocity);
  }
  const auto& resolve = r.has("resolve") ? r.at("resolve") : nlohmann::json("second");
  if (resolve == "first")
    p.resolve = 0;
  else if (resolve == "second")
    p.resolve = 1;
  else if (resolve.is_number_integer() && resolve.get<int64_t>() >= 0 &&
           resolve.get<int64_t>() < int64_t(scene.objects.size()))
    p.resolve = resolve.get<size_t>();
  else
    r.fail("resolve", "must be \"first\", \"second\" or an object index");
  if (p.resolve >= scene.objects.size())
    r.fail("resolve", "names object " + std::to_string(p.resolve) + " of a scene with " +
                          std::to_string(scene.objects.size()));
  return std::make_unique<CollisionMotion>(std::move(p));
}

}  // namespace ddmesh
