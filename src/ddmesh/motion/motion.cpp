#include "ddmesh/motion/motion.hpp"

#include <map>
#include <mutex>

#include "ddmesh/core/error.hpp"
#include "ddmesh/motion/collision.hpp"
#include "ddmesh/motion/rigid.hpp"
#include "ddmesh/motion/vdb_velocity.hpp"
#include "ddmesh/motion/velocity_field.hpp"
#include "ddmesh/motion/weathering.hpp"
#include "ddmesh/scene/scene.hpp"

namespace ddmesh {

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, MotionFactory> factories = {
      {"rigid", [](const Scene& s, const JsonReader& r) { return make_rigid_motion(s, r, false); }},
      {"jitter", [](const Scene& s, const JsonReader& r) { return make_rigid_motion(s, r, true); }},
      {"weathering", make_weathering_motion},
      {"collision", make_collision_motion},
      {"velocity_field", make_velocity_field_motion},
      {"vdb_velocity", make_vdb_velocity_motion},
  };
};

Registry& registry() {
  static Registry r;
  return r;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

void register_motion(const std::string& type, MotionFactory factory) {
  std::lock_guard<std::mutex> lock(registry().mutex);
  registry().factories[type] = std::move(factory);
}

std::vector<std::string> motion_types() {
  std::lock_guard<std::mutex> lock(registry().mutex);
  std::vector<std::string> names;
  for (const auto& [name, f] : registry().factories) names.push_back(name);
  return names;
}

std::unique_ptr<Motion> make_motion(const Scene& scene, const std::string& origin) {
  const JsonReader r(scene.motion, origin + ": motion");
  if (!scene.motion.is_object()) r.fail("type", "the motion must be an object");
  const std::string type = r.string("type", "");
  MotionFactory factory;
  {
    std::lock_guard<std::mutex> lock(registry().mutex);
    const auto it = registry().factories.find(type);
    if (it != registry().factories.end()) factory = it->second;
  }
  if (!factory) {
    const std::string known = joined(motion_types());
    r.fail("type", r.has("type") ? "unknown motion '" + type + "' (known: " + known + ")"
                                 : "missing (one of: " + known + ")");
  }
  return factory(scene, r);
}

}  // namespace ddmesh
