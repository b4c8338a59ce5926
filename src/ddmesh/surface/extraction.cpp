#include "ddmesh/surface/extraction.hpp"

#include <algorithm>
#include <map>

namespace ddmesh {

std::vector<MaterialSurface> material_surfaces(const TetMesh& mesh) {
  std::map<Label, MaterialSurface> by_material;
  for_each_surface_face(mesh, [&](Label m, const std::array<uint32_t, 3>& corners, Label across) {
    MaterialSurface& s = by_material[m];
    s.faces.push_back(corners);
    s.across.push_back(across);
  });
  uint32_t vertex_count = 0;
  for (const auto& [m, s] : by_material)
    for (const auto& f : s.faces)
      for (uint32_t v : f) vertex_count = std::max(vertex_count, v + 1);
  std::vector<int32_t> local(vertex_count, -1);  // a frame vertex's index in the surface
  std::vector<MaterialSurface> out;
  for (auto& [m, s] : by_material) {
    s.material = m;
    // Renumber the frame's vertex indices into the surface's own 0..#SV-1, in their order.
    for (const auto& f : s.faces)
      for (uint32_t v : f)
        if (local[v] < 0) local[v] = 0, s.vertices.push_back(v);
    std::sort(s.vertices.begin(), s.vertices.end());
    for (size_t i = 0; i < s.vertices.size(); ++i) local[s.vertices[i]] = int32_t(i);
    for (auto& f : s.faces)
      for (auto& v : f) v = uint32_t(local[v]);
    for (uint32_t v : s.vertices) local[v] = -1;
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

std::vector<Vec3> vertex_normals(const MaterialSurface& s, const std::vector<Vec3>& positions,
                                 const std::vector<int32_t>* index_of) {
  const auto at = [&](uint32_t v) { return index_of ? (*index_of)[v] : int32_t(v); };
  std::vector<Vec3> n(s.vertices.size());
  for (const auto& f : s.faces) {
    const int32_t i = at(s.vertices[f[0]]), j = at(s.vertices[f[1]]), k = at(s.vertices[f[2]]);
    if (i < 0 || j < 0 || k < 0) continue;
    const Vec3 a = cross(positions[j] - positions[i], positions[k] - positions[i]);
    for (int c = 0; c < 3; ++c) n[f[c]] += a;
  }
  for (Vec3& v : n)
    if (const double len = norm(v); len > 0) v = v / len;
  return n;
}

}  // namespace ddmesh
