#include "ddmesh/motion/motion.hpp"

#include "ddmesh/error.hpp"
#include "ddmesh/io/json_reader.hpp"
#include "ddmesh/motion/rigid.hpp"
#include "ddmesh/scene.hpp"
#include "ddmesh/shapes/sampling.hpp"

namespace ddmesh {

std::unique_ptr<Motion> make_motion(const Scene& scene, const std::string& origin) {
  const JsonReader r(scene.motion, origin + ": motion");
  const std::string type = r.string("type", "");
  RigidMotionParams p;
  if (type == "rigid") {
    r.only_keys(
        {"type", "rotate_deg_per_frame", "translate_per_frame", "center", "jitter", "objects"});
    p.rotate_deg_per_frame = r.vec3("rotate_deg_per_frame", {});
    p.translate_per_frame = r.vec3("translate_per_frame", {});
    p.center = r.vec3("center", {});
  } else if (type == "jitter") {
    r.only_keys({"type", "jitter", "objects"});
  } else {
    r.fail("type", r.has("type") ? "unknown motion '" + type + "' (known: rigid, jitter)"
                                 : "missing (one of: rigid, jitter)");
  }
  const double jitter = r.number("jitter", 0.0);
  if (jitter < 0 || jitter > 0.5)
    r.fail("jitter", "must be in [0, 0.5] (units of spacing; more would tangle the mesh)");
  p.jitter = jitter * scene.spacing;
  p.seed = scene.seed;
  p.objects = &scene.objects;
  p.lattice_clearance = lattice_clearance(scene);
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
