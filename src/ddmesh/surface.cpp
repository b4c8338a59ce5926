#include "ddmesh/surface.hpp"

#include <algorithm>
#include <numeric>

#include "ddmesh/geometry.hpp"

namespace ddmesh {

std::vector<MaterialSurface> material_surfaces(const TetMesh& mesh) {
  std::map<Label, MaterialSurface> by_material;
  for (size_t c = 0; c < mesh.size(); ++c) {
    const Label m = mesh.labels[c];
    if (m == kAir) continue;
    for (int i = 0; i < 4; ++i) {
      const int32_t n = mesh.neighbors[c][i];
      if (n >= 0 && mesh.labels[n] == m) continue;
      const auto& v = mesh.cells[c];
      const auto& f = kOutwardFace[i];
      by_material[m].faces.push_back({v[f[0]], v[f[1]], v[f[2]]});
    }
  }
  std::vector<MaterialSurface> out;
  for (auto& [m, s] : by_material) {
    s.material = m;
    // Renumber the frame's vertex indices into the surface's own 0..#SV-1.
    for (const auto& f : s.faces) s.vertices.insert(s.vertices.end(), f.begin(), f.end());
    std::sort(s.vertices.begin(), s.vertices.end());
    s.vertices.erase(std::unique(s.vertices.begin(), s.vertices.end()), s.vertices.end());
    for (auto& f : s.faces)
      for (auto& v : f)
        v = uint32_t(std::lower_bound(s.vertices.begin(), s.vertices.end(), v) -
                     s.vertices.begin());
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<VertexClass> classify_vertices(const TetMesh& mesh, size_t vertex_count) {
  constexpr Label kUnseen = -1;
  std::vector<Label> first(vertex_count, kUnseen);
  std::vector<uint8_t> mixed(vertex_count, 0);
  auto see = [&](uint32_t v, Label l) {
    if (first[v] == kUnseen)
      first[v] = l;
    else if (first[v] != l)
      mixed[v] = 1;
  };
  for (size_t c = 0; c < mesh.size(); ++c)
    for (int i = 0; i < 4; ++i) {
      see(mesh.cells[c][i], mesh.labels[c]);
      if (mesh.neighbors[c][i] < 0)  // a hull face: its vertices also touch the outside air
        for (int k : kOutwardFace[i]) see(mesh.cells[c][k], kAir);
    }
  std::vector<VertexClass> out(vertex_count, VertexClass::kAirOnly);
  for (size_t v = 0; v < vertex_count; ++v)
    out[v] = mixed[v] ? VertexClass::kBorder
                      : (first[v] > kAir ? VertexClass::kFloater : VertexClass::kAirOnly);
  return out;
}

namespace {

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

std::map<Label, MaterialStats> material_stats(const std::vector<Vec3>& positions,
                                              const TetMesh& mesh,
                                              const std::vector<MaterialSurface>& surfaces) {
  std::map<Label, MaterialStats> stats;
  for (size_t c = 0; c < mesh.size(); ++c) {
    if (mesh.labels[c] == kAir) continue;
    const auto& v = mesh.cells[c];
    stats[mesh.labels[c]].volume +=
        signed_volume({positions[v[0]], positions[v[1]], positions[v[2]], positions[v[3]]});
  }
  for (const MaterialSurface& s : surfaces) {
    MaterialStats& st = stats[s.material];
    st.faces = int64_t(s.faces.size());
    st.vertices = int64_t(s.vertices.size());
    // Edges as (low vertex, high vertex, face), sorted so that a run shares one edge.
    std::vector<std::array<uint32_t, 3>> edges;
    edges.reserve(3 * s.faces.size());
    for (uint32_t f = 0; f < s.faces.size(); ++f) {
      const auto& t = s.faces[f];
      const Vec3 a = positions[s.vertices[t[0]]], b = positions[s.vertices[t[1]]],
                 c = positions[s.vertices[t[2]]];
      st.area += 0.5 * norm(cross(b - a, c - a));
      for (int k = 0; k < 3; ++k)
        edges.push_back({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]), f});
    }
    std::sort(edges.begin(), edges.end());
    std::vector<uint32_t> parent(s.faces.size());
    std::iota(parent.begin(), parent.end(), 0u);
    int64_t unique_edges = 0;
    bool closed = true;
    for (size_t i = 0; i < edges.size();) {
      size_t j = i;
      while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) {
        parent[find_root(parent, edges[j][2])] = find_root(parent, edges[i][2]);
        ++j;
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
    st.euler_characteristic = st.vertices - unique_edges + st.faces;
    for (uint32_t f = 0; f < parent.size(); ++f) st.components += find_root(parent, f) == f;
  }
  return stats;
}

}  // namespace ddmesh
