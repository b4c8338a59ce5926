#include "ddmesh/surface/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "ddmesh/bucket_sort.hpp"

namespace ddmesh {

namespace {

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

// Faces of each piece (vertex-connected), largest first.
std::vector<int64_t> pieces(size_t vertex_count, const std::vector<std::array<uint32_t, 3>>& F) {
  std::vector<uint32_t> parent(vertex_count);
  std::iota(parent.begin(), parent.end(), 0u);
  for (const auto& f : F)
    for (int k = 1; k < 3; ++k) parent[find_root(parent, f[k])] = find_root(parent, f[0]);
  std::vector<int64_t> count(vertex_count, 0);
  for (const auto& f : F) ++count[find_root(parent, f[0])];
  std::vector<int64_t> out;
  for (int64_t c : count)
    if (c > 0) out.push_back(c);
  std::sort(out.begin(), out.end(), std::greater<>());
  return out;
}

// The angles (degrees) between the normals of the two faces of each edge of exactly two.
std::vector<double> crease_angles(const std::vector<Vec3>& V,
                                  const std::vector<std::array<uint32_t, 3>>& F) {
  struct EdgeFace {
    uint32_t a, b, face;
    bool operator<(const EdgeFace& o) const { return a != o.a ? a < o.a : b < o.b; }
  };
  std::vector<EdgeFace> edges;
  edges.reserve(3 * F.size());
  std::vector<Vec3> normals(F.size());
  for (uint32_t f = 0; f < F.size(); ++f) {
    const auto& t = F[f];
    const Vec3 n = cross(V[t[1]] - V[t[0]], V[t[2]] - V[t[0]]);
    const double len = norm(n);
    normals[f] = len > 0 ? n / len : Vec3{};
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), f});
    }
  }
  bucket_sort(edges, V.size(), [](const EdgeFace& e) { return e.a; });
  std::vector<double> angles;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    if (j - i == 2) {
      const double c =
          std::clamp(dot(normals[edges[i].face], normals[edges[i + 1].face]), -1.0, 1.0);
      angles.push_back(std::acos(c) * 180 / std::numbers::pi);
    }
    i = j;
  }
  return angles;
}

}  // namespace

double SurfaceFidelity::stray_share() const {
  if (faces == 0 || piece_faces.empty()) return 0;
  return double(faces - piece_faces[0]) / double(faces);
}

SurfaceFidelity surface_fidelity(const std::vector<Vec3>& V,
                                 const std::vector<std::array<uint32_t, 3>>& F,
                                 const Solid& exact) {
  SurfaceFidelity out;
  out.faces = int64_t(F.size());
  double six_volume = 0, sum2 = 0;
  size_t samples = 0;
  const auto measure = [&](Vec3 p) {
    const double d = std::fabs(exact.signed_distance(p));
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
  out.piece_faces = pieces(V.size(), F);
  std::vector<double> angles = crease_angles(V, F);
  if (!angles.empty()) {
    const size_t k = std::min(angles.size() - 1, size_t(0.99 * double(angles.size())));
    std::nth_element(angles.begin(), angles.begin() + k, angles.end());
    out.crease_p99_deg = angles[k];
  }
  return out;
}

}  // namespace ddmesh
