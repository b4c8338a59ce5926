#include "ddmesh/surface/faithfulness.hpp"

#include <cstdio>

namespace ddmesh {

namespace {

// Whether object `object` is its material's only one.
bool alone(const Scene& scene, size_t object) {
  for (size_t o = 0; o < scene.objects.size(); ++o)
    if (o != object && scene.objects[o].material == scene.objects[object].material) return false;
  return true;
}

}  // namespace

std::string point_text(Vec3 p) {
  char text[100];
  std::snprintf(text, sizeof text, "(%.4g, %.4g, %.4g)", p.x, p.y, p.z);
  return text;
}

std::vector<Vec3> unfaithful_samples(const Scene& scene, const Frame& f,
                                     const std::vector<MaterialSurface>& surfaces,
                                     const std::map<Label, MaterialStats>& stats, size_t object) {
  if (!alone(scene, object)) return {};
  const Label material = scene.objects[object].material;
  const Solid& solid = *scene.objects[object].solid;
  const auto st = stats.find(material);
  if (st != stats.end() && st->second.closed &&
      st->second.euler_characteristic ==
          solid.euler_characteristic().value_or(st->second.euler_characteristic))
    return {};  // faithful
  std::vector<uint8_t> on_surface(f.points.size(), 0);
  for (const MaterialSurface& s : surfaces)
    if (s.material == material)
      for (uint32_t v : s.vertices) on_surface[v] = 1;
  // A sample is buried, and rightly off the surface, when the solid is on all six sides of
  // it (a face of a self-intersecting mesh inside another part of it).
  const double e = 0.25 * scene.spacing;
  auto buried = [&](Vec3 p) {
    for (int a = 0; a < 3; ++a)
      for (double s : {-e, e}) {
        Vec3 q = p;
        q[a] += s;
        if (solid.signed_distance(q) >= 0) return false;
      }
    return true;
  };
  std::vector<Vec3> lost;
  for (size_t v = 0; v < f.points.size(); ++v)
    if (f.points.object[v] == int32_t(object) && (f.points.flags[v] & ~kRefined) == 0 &&
        !on_surface[v] && !buried(f.points.positions[v]))
      lost.push_back(f.points.positions[v]);
  return lost;
}

std::string unfaithful_reason(const Scene& scene, const Frame& frame,
                              const std::vector<MaterialSurface>& surfaces,
                              const std::map<Label, MaterialStats>& stats, size_t object) {
  const Label material = scene.objects[object].material;
  const auto it = stats.find(material);
  if (it == stats.end()) return "no cell of material " + std::to_string(material);
  const MaterialStats& st = it->second;
  if (!st.closed)
    return "the surface is not closed near " + point_text(st.defect) + ", an edge of " +
           std::to_string((long long)st.defect_faces) + " faces";
  if (alone(scene, object)) {
    const auto expected = scene.objects[object].solid->euler_characteristic();
    if (expected && st.euler_characteristic != *expected) {
      const auto lost = unfaithful_samples(scene, frame, surfaces, stats, object);
      return "the surface has Euler characteristic " + std::to_string(st.euler_characteristic) +
             " in " + std::to_string(st.components) + " pieces, its solid " +
             std::to_string(*expected) +
             (lost.empty() ? "" : " (a sample left off it near " + point_text(lost[0]) + ")");
    }
  }
  if (st.pinched_vertices)
    return "the surface pinches at " + std::to_string(st.pinched_vertices) +
           " vertices (two or more fans of faces)";
  return "";
}

}  // namespace ddmesh
