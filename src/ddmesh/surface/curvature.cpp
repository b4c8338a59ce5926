#include "ddmesh/surface/curvature.hpp"

#include "ddmesh/core/chunked.hpp"

namespace ddmesh {

VertexCurvature vertex_curvature(const std::vector<Vec3>& positions, const MaterialSurface& surface,
                                 int threads) {
  const size_t n = surface.vertices.size();
  VertexCurvature out;
  out.normal.assign(n, Vec3{});
  out.mean.assign(n, 0.0);
  out.area.assign(n, 0.0);
  std::vector<Vec3> laplacian(n, Vec3{});  // sum_j (cot a + cot b)(x_i - x_j)
  // Each thread adds the faces' terms to the vertices of its part only, in face order.
  for_each_part(n, threads, [&](size_t lo, size_t hi) {
    const auto mine = [&](uint32_t v) { return v >= lo && v < hi; };
    for (const auto& f : surface.faces) {
      if (!mine(f[0]) && !mine(f[1]) && !mine(f[2])) continue;
      const Vec3 x[3] = {positions[surface.vertices[f[0]]], positions[surface.vertices[f[1]]],
                         positions[surface.vertices[f[2]]]};
      const Vec3 twice_area_normal = cross(x[1] - x[0], x[2] - x[0]);
      const double area = 0.5 * norm(twice_area_normal);
      if (!(area > 0)) continue;  // a degenerate face adds nothing
      double cot[3];              // cotangent of the angle at each corner
      bool obtuse[3];
      for (int k = 0; k < 3; ++k) {
        const Vec3 a = x[(k + 1) % 3] - x[k], b = x[(k + 2) % 3] - x[k];
        cot[k] = dot(a, b) / (2 * area);
        obtuse[k] = dot(a, b) < 0;
      }
      const bool any_obtuse = obtuse[0] || obtuse[1] || obtuse[2];
      for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;  // the edge opposite corner k
        const Vec3 e = x[i] - x[j];
        if (mine(f[i])) laplacian[f[i]] += cot[k] * e;
        if (mine(f[j])) laplacian[f[j]] -= cot[k] * e;
        if (!mine(f[k])) continue;
        out.normal[f[k]] += twice_area_normal;
        // Mixed area: the Voronoi part of the face for a non-obtuse face, else area/2 at the
        // obtuse corner and area/4 at the others.
        if (!any_obtuse) {
          const Vec3 to_i = x[i] - x[k], to_j = x[j] - x[k];
          out.area[f[k]] += (dot(to_i, to_i) * cot[j] + dot(to_j, to_j) * cot[i]) / 8;
        } else {
          out.area[f[k]] += obtuse[k] ? area / 2 : area / 4;
        }
      }
    }
  });
  for (size_t v = 0; v < n; ++v) {
    const double len = norm(out.normal[v]);
    if (len > 0) out.normal[v] = (1 / len) * out.normal[v];
    if (out.area[v] > 0) out.mean[v] = dot(laplacian[v], out.normal[v]) / (4 * out.area[v]);
  }
  return out;
}

}  // namespace ddmesh
