#include "ddmesh/run/diagnosis.hpp"

#include "ddmesh/surface/faithfulness.hpp"

namespace ddmesh {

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

}  // namespace

std::vector<std::string> initial_frame_warnings(const Scene& scene, const Frame& frame,
                                                const std::vector<MaterialSurface>& surfaces,
                                                const std::map<Label, MaterialStats>& stats) {
  bool darts = false;  // some object sampled by darts alone: refinement is the way out
  for (const auto& o : scene.objects) darts = darts || o.sampling == Sampling::kBlueNoise;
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
