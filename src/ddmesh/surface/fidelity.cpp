#include "ddmesh/surface/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "ddmesh/surface/statistics.hpp"

namespace ddmesh {

double SurfaceFidelity::stray_share() const {
  return faces == 0 ? 0 : double(faces - largest_piece_faces) / double(faces);
}

SurfaceFidelity surface_fidelity(const std::vector<Vec3>& V,
                                 const std::vector<std::array<uint32_t, 3>>& F,
                                 const Solid& exact) {
  return surface_fidelity(V, F, [&](Vec3 p) { return exact.signed_distance(p); }, {});
}

SurfaceFidelity surface_fidelity(const std::vector<Vec3>& V,
                                 const std::vector<std::array<uint32_t, 3>>& F,
                                 const std::function<double(Vec3)>& signed_distance,
                                 const std::function<bool(Vec3)>& at_edge) {
  SurfaceFidelity out;
  out.faces = int64_t(F.size());
  double six_volume = 0, sum2 = 0;
  size_t samples = 0;
  const auto measure = [&](Vec3 p) {
    const double d = std::fabs(signed_distance(p));
    sum2 += d * d;
    out.max_distance = std::max(out.max_distance, d);
    ++samples;
  };
  std::vector<uint8_t> on_face(V.size(), 0);
  for (const auto& t : F) on_face[t[0]] = on_face[t[1]] = on_face[t[2]] = 1;
  for (size_t v = 0; v < V.size(); ++v)
    if (on_face[v]) measure(V[v]);
  for (const auto& t : F) {
    six_volume += dot(V[t[0]], cross(V[t[1]], V[t[2]]));
    measure((V[t[0]] + V[t[1]] + V[t[2]]) / 3.0);
  }
  out.volume = std::fabs(six_volume) / 6;
  out.rms_distance = samples ? std::sqrt(sum2 / double(samples)) : 0;
  MaterialSurface surface{1, std::vector<uint32_t>(V.size()), F, {}};
  std::iota(surface.vertices.begin(), surface.vertices.end(), 0u);
  const MaterialStats st = material_stats(V, TetMesh{}, {surface}, at_edge).at(1);
  out.pieces = st.components;
  out.largest_piece_faces = st.largest_piece_faces;
  out.crease_p99_deg = st.crease_p99_deg;
  out.smooth_crease_p99_deg = st.smooth_crease_p99_deg;
  out.edge_share = st.edge_share;
  return out;
}

}  // namespace ddmesh
