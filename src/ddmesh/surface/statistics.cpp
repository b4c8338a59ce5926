#include "ddmesh/surface/statistics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

#include "ddmesh/core/bucket_sort.hpp"
#include "ddmesh/core/chunked.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/surface/fans.hpp"

namespace ddmesh {

namespace {

// The 99th percentile of the angles of these cosines, in degrees (0 when there are none): the
// angle of the cosine at that rank from the top, since the angle falls as the cosine grows
// (one acos, not one an edge).
double p99(std::vector<double>& cosines) {
  if (cosines.empty()) return 0;
  const size_t k = std::min(cosines.size() - 1, size_t(0.99 * double(cosines.size())));
  std::nth_element(cosines.begin(), cosines.begin() + k, cosines.end(), std::greater<>());
  return std::acos(cosines[k]) * 180 / std::numbers::pi;
}

// Each material's volume, the sum of its cells' (in cell order, run by run of one material in
// each chunk), into stats.
void add_volumes(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads,
                 std::map<Label, MaterialStats>& stats) {
  // The sum of each run of one material's cells within a chunk, in order.
  const auto runs = collect_in_order<std::pair<Label, double>>(
      mesh.size(), threads,
      [&](size_t begin, size_t end, std::vector<std::pair<Label, double>>& out) {
        const size_t first = out.size();  // a run does not go on from the chunk before
        for (size_t c = begin; c < end; ++c) {
          const Label m = mesh.labels[c];
          if (m == kAir) continue;
          if (out.size() == first || out.back().first != m) out.emplace_back(m, 0.0);
          const auto& v = mesh.cells[c];
          out.back().second +=
              signed_volume({positions[v[0]], positions[v[1]], positions[v[2]], positions[v[3]]});
        }
      });
  for (const auto& [m, volume] : runs) stats[m].volume += volume;
}

// The surface's pinched vertices (pinched_keys, one link a face corner).
int64_t pinched_vertices(const MaterialSurface& s, int threads) {
  std::vector<CornerLink> links(3 * s.faces.size());  // key: the surface's vertex
  for_each_index(s.faces.size(), threads, [&](size_t f) {
    const auto& t = s.faces[f];
    for (int k = 0; k < 3; ++k)
      links[3 * f + k] = {uint64_t(t[k]) << 32, t[(k + 1) % 3], t[(k + 2) % 3]};
  });
  return int64_t(pinched_keys(std::move(links), s.vertices.size(), threads).size());
}

// The pieces of the faces joined in the union-find forest `parent`: their count and the
// largest and smallest pieces' faces, into st.
void count_pieces(std::vector<uint32_t>& parent, MaterialStats& st) {
  std::vector<int64_t> piece(parent.size(), 0);  // faces, at each root
  for (uint32_t f = 0; f < parent.size(); ++f) ++piece[find_root(parent, f)];
  for (uint32_t f = 0; f < parent.size(); ++f)
    if (piece[f] > 0) {
      ++st.components;
      st.largest_piece_faces = std::max(st.largest_piece_faces, piece[f]);
      st.smallest_piece_faces =
          st.components == 1 ? piece[f] : std::min(st.smallest_piece_faces, piece[f]);
    }
}

}  // namespace

std::map<Label, MaterialStats> material_stats(const std::vector<Vec3>& positions,
                                              const TetMesh& mesh,
                                              const std::vector<MaterialSurface>& surfaces,
                                              const std::function<bool(Vec3)>& at_edge,
                                              int threads) {
  std::map<Label, MaterialStats> stats;
  add_volumes(positions, mesh, threads, stats);
  for (const MaterialSurface& s : surfaces) {
    MaterialStats& st = stats[s.material];
    st.faces = int64_t(s.faces.size());
    st.vertices = int64_t(s.vertices.size());
    // Edges as (low vertex, high vertex, face), sorted so that a run shares one edge.
    std::vector<std::array<uint32_t, 3>> edges(3 * s.faces.size());
    std::vector<Vec3> normals(s.faces.size());  // unit, or 0 for a face of no area
    // One pass over the faces: each writes its normal and edges, and gives its area to the sum.
    st.area = sum_in_order(s.faces.size(), threads, [&](size_t f) {
      const auto& t = s.faces[f];
      const Vec3 a = positions[s.vertices[t[0]]];
      const Vec3 n = cross(positions[s.vertices[t[1]]] - a, positions[s.vertices[t[2]]] - a);
      const double twice_area = norm(n);
      if (twice_area > 0) normals[f] = n / twice_area;
      for (int k = 0; k < 3; ++k)
        edges[3 * f + k] = {std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]),
                            uint32_t(f)};
      return 0.5 * twice_area;
    });
    bucket_sort(
        edges, s.vertices.size(), [](const auto& e) { return e[0]; }, std::less<>(), threads);
    std::vector<uint32_t> parent(s.faces.size());
    std::iota(parent.begin(), parent.end(), 0u);
    int64_t unique_edges = 0;
    bool closed = true;
    std::vector<double> creases, smooth;  // cosines, one an edge of exactly two faces; those
                                          // not at_edge
    size_t sharp = 0;
    for (size_t i = 0; i < edges.size();) {
      size_t j = i;
      while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) {
        parent[find_root(parent, edges[j][2])] = find_root(parent, edges[i][2]);
        ++j;
      }
      if (j - i == 2) {
        const double cosine = dot(normals[edges[i][2]], normals[edges[i + 1][2]]);
        creases.push_back(std::clamp(cosine, -1.0, 1.0));
        if (at_edge && at_edge(0.5 * (positions[s.vertices[edges[i][0]]] +
                                      positions[s.vertices[edges[i][1]]])))
          ++sharp;
        else if (at_edge)
          smooth.push_back(creases.back());
      }
      if (j - i != 2 && closed) {
        closed = false;  // the first edge not shared by exactly two faces: where to look
        st.defect = 0.5 * (positions[s.vertices[edges[i][0]]] + positions[s.vertices[edges[i][1]]]);
        st.defect_faces = int64_t(j - i);
      }
      ++unique_edges;
      i = j;
    }
    st.closed = closed && !s.faces.empty();
    st.pinched_vertices = pinched_vertices(s, threads);
    st.euler_characteristic = st.vertices - unique_edges + st.faces;
    count_pieces(parent, st);
    if (at_edge) {
      st.smooth_crease_p99_deg = p99(smooth);
      st.edge_share = creases.empty() ? 0 : double(sharp) / double(creases.size());
    }
    st.crease_p99_deg = p99(creases);
  }
  return stats;
}

}  // namespace ddmesh
