#include "ddmesh/surface/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "ddmesh/surface/statistics.hpp"

namespace ddmesh {

double SurfaceFidelity::stray_share() const {
  return faces == 0 ? 0 : double(faces - largest_piece_faces) / double(faces);
}

namespace {

// The 99th percentile of `angles` (0 when empty).
double p99(std::vector<double>& angles) {
  if (angles.empty()) return 0;
  const size_t k = std::min(angles.size() - 1, size_t(0.99 * double(angles.size())));
  std::nth_element(angles.begin(), angles.begin() + k, angles.end());
  return angles[k];
}

// smooth_crease_p99_deg and edge_share: the angles between the normals of the two faces of
// each edge of exactly two, split by whether the edge's midpoint is at a sharp edge.
void split_creases(const std::vector<Vec3>& V, const std::vector<std::array<uint32_t, 3>>& F,
                   const std::function<bool(Vec3)>& at_edge, SurfaceFidelity& out) {
  std::vector<std::array<uint32_t, 3>> edges;  // lower vertex, upper vertex, face
  for (uint32_t f = 0; f < F.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = F[f][k], b = F[f][(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), f});
    }
  std::sort(edges.begin(), edges.end());
  const auto normal = [&](uint32_t f) {  // unit, or 0 for a face of no area
    const Vec3 n = cross(V[F[f][1]] - V[F[f][0]], V[F[f][2]] - V[F[f][0]]);
    const double length = norm(n);
    return length > 0 ? n / length : Vec3{};
  };
  std::vector<double> smooth;
  size_t two = 0, sharp = 0;
  for (size_t i = 0, j; i < edges.size(); i = j) {
    for (j = i; j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1];) ++j;
    if (j - i != 2) continue;
    ++two;
    if (at_edge(0.5 * (V[edges[i][0]] + V[edges[i][1]]))) {
      ++sharp;
      continue;
    }
    const double cosine = dot(normal(edges[i][2]), normal(edges[i + 1][2]));
    smooth.push_back(std::acos(std::clamp(cosine, -1.0, 1.0)) * 180 / std::numbers::pi);
  }
  out.smooth_crease_p99_deg = p99(smooth);
  out.edge_share = two ? double(sharp) / double(two) : 0;
}

}  // namespace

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
  const MaterialStats st = material_stats(V, TetMesh{}, {surface}).at(1);
  out.pieces = st.components;
  out.largest_piece_faces = st.largest_piece_faces;
  out.crease_p99_deg = st.crease_p99_deg;
  if (at_edge) split_creases(V, F, at_edge, out);
  return out;
}

}  // namespace ddmesh
