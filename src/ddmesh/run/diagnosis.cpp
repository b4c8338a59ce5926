#include "ddmesh/run/diagnosis.hpp"

#include <cstdio>

namespace ddmesh {

std::vector<Vec3> unfaithful_samples(const Scene& scene, const Frame& f,
                                     const std::vector<MaterialSurface>& surfaces,
                                     const std::map<Label, MaterialStats>& stats, size_t object) {
  const Label material = scene.objects[object].material;
  for (size_t o = 0; o < scene.objects.size(); ++o)
    if (o != object && scene.objects[o].material == material) return {};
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

namespace {

// The index of the material's object when it has only one, else -1.
int only_object(const Scene& scene, Label material) {
  int only = -1;
  for (size_t o = 0; o < scene.objects.size(); ++o)
    if (scene.objects[o].material == material) {
      if (only >= 0) return -1;
      only = int(o);
    }
  return only;
}

std::string point_text(Vec3 p) {
  char text[100];
  std::snprintf(text, sizeof text, "(%.4g, %.4g, %.4g)", p.x, p.y, p.z);
  return text;
}

}  // namespace

std::vector<std::string> initial_frame_warnings(const Scene& scene, const Frame& frame,
                                                const std::vector<MaterialSurface>& surfaces,
                                                const std::map<Label, MaterialStats>& stats) {
  bool darts = false;  // some object sampled by darts: refinement is the way out
  for (const auto& o : scene.objects) darts = darts || !o.delaunay_refinement;
  const std::string too_thin =
      "; a part may be too thin for spacing " + std::to_string(scene.spacing) +
      (darts ? " (\"sampling\": \"delaunay_refinement\" samples an object where it is thin)" : "");
  std::vector<std::string> warnings;
  for (const auto& [material, st] : stats) {
    const std::string name = "material " + std::to_string(material);
    if (!st.closed) {
      warnings.push_back(name + ": the initial surface is not closed near " +
                         point_text(st.defect) + ", an edge of " +
                         std::to_string((long long)st.defect_faces) + " faces" + too_thin);
      continue;
    }
    // With one object of the material, its topology is known (unknown for a
    // self-intersecting mesh: then nothing to compare).
    const int only = only_object(scene, material);
    const int64_t expected =
        only >= 0
            ? scene.objects[only].solid->euler_characteristic().value_or(st.euler_characteristic)
            : st.euler_characteristic;
    const std::string pinched = st.pinched_vertices
                                    ? ", " + std::to_string(st.pinched_vertices) +
                                          " vertices where it pinches (two or more fans of faces)"
                                    : "";
    if (st.euler_characteristic != expected) {
      const auto lost = unfaithful_samples(scene, frame, surfaces, stats, size_t(only));
      const std::string where = lost.empty() ? "" : " near " + point_text(lost[0]);
      warnings.push_back(name + ": the initial surface has Euler characteristic " +
                         std::to_string(st.euler_characteristic) + " in " +
                         std::to_string(st.components) + " pieces, its object " +
                         std::to_string(expected) + pinched + where + too_thin);
    } else if (st.pinched_vertices) {
      warnings.push_back(name + ": the initial surface is not a manifold" + pinched + too_thin);
    }
  }
  return warnings;
}

}  // namespace ddmesh
