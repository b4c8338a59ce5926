#include "ddmesh/motion/collision.hpp"

#include <cmath>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/random.hpp"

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

CollisionParams collision_params(const Scene& scene, const JsonReader& r) {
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
  return p;
}

std::unique_ptr<Motion> make_collision_motion(const Scene& scene, const JsonReader& r) {
  return std::make_unique<CollisionMotion>(collision_params(scene, r));
}

CollisionShape::CollisionShape(const Scene& scene, int64_t frame) : frame_(frame) {
  if (!scene.motion.is_object() || scene.motion.value("type", "") != "collision" ||
      scene.objects.size() != 2 || scene.objects[0].material != scene.objects[1].material)
    throw InputError(scene.name + ": the exact collision shape needs a collision motion of two " +
                     "objects of one material");
  const CollisionParams p =
      collision_params(scene, JsonReader(scene.motion, scene.name + ": motion"));
  const size_t other = 1 - p.resolve;
  o_ = scene.objects[other].solid.get();
  r_ = scene.objects[p.resolve].solid.get();
  v_o_ = p.velocities[other];
  v_r_ = p.velocities[p.resolve];
}

CollisionShape::Parts CollisionShape::parts(Vec3 p) const {
  const Vec3 a = p - double(frame_) * v_o_, d = v_o_ - v_r_;
  double swept = INFINITY;  // the union of R - s d: the least of their distances
  for (int64_t s = 0; s < frame_; ++s)
    swept = std::min(swept, r_->signed_distance(a + double(s) * d));
  return {o_->signed_distance(a), swept, r_->signed_distance(p - double(frame_) * v_r_)};
}

double CollisionShape::signed_distance(Vec3 p) const { return parts(p).shape(); }

bool CollisionShape::at_edge(Vec3 p, double r) const {
  const Parts d = parts(p);
  if (!(std::fabs(d.shape()) < r)) return false;
  const bool bite = std::fabs(d.o) < r && std::fabs(d.swept) < r;
  const bool meeting = std::fabs(d.remnant()) < r && std::fabs(d.r) < r;
  return bite || meeting;
}

double CollisionShape::volume(double cell) const {
  // The box of O(t) and R(t): each solid's box moved as the solid is.
  const auto [olo, ohi] = o_->bounding_box();
  const auto [rlo, rhi] = r_->bounding_box();
  const Vec3 to = double(frame_) * v_o_, tr = double(frame_) * v_r_, d = v_o_ - v_r_;
  const Vec3 lo = min(olo + to, rlo + tr), hi = max(ohi + to, rhi + tr);
  int64_t n[3];
  for (int a = 0; a < 3; ++a)
    n[a] = std::max<int64_t>(1, int64_t(std::ceil((hi[a] - lo[a]) / cell)));
  const Vec3 step{(hi.x - lo.x) / double(n[0]), (hi.y - lo.y) / double(n[1]),
                  (hi.z - lo.z) / double(n[2])};
  int64_t inside = 0;
#pragma omp parallel for reduction(+ : inside) schedule(dynamic, 1)
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t i = 0; i < n[0]; ++i) {
        const uint64_t c = uint64_t((k * n[1] + j) * n[0] + i);
        const Vec3 p = lo + Vec3{(double(i) + hash_uniform(c, 0, 0)) * step.x,
                                 (double(j) + hash_uniform(c, 1, 0)) * step.y,
                                 (double(k) + hash_uniform(c, 2, 0)) * step.z};
        bool in = r_->contains(p - tr);
        if (!in && o_->contains(p - to)) {  // in O(t) unless captured: in some R - s d
          in = true;
          for (int64_t s = 0; in && s < frame_; ++s) in = !r_->contains(p - to + double(s) * d);
        }
        inside += in;
      }
  return double(inside) * step.x * step.y * step.z;
}

}  // namespace ddmesh
