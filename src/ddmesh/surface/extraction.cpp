#include "ddmesh/surface/extraction.hpp"

#include <algorithm>
#include <atomic>
#include <map>

#include "ddmesh/core/chunked.hpp"

namespace ddmesh {

namespace {

// A face of a material cell on its material's surface (for_each_surface_face_of's arguments).
struct SurfaceFace {
  Label material;
  std::array<uint32_t, 3> corners;
  Label across;
};

// Every surface face of every material cell, cell by cell, found on `threads` threads.
std::vector<SurfaceFace> surface_faces(const TetMesh& mesh, int threads) {
  return collect_in_order<SurfaceFace>(
      mesh.size(), threads, [&](size_t begin, size_t end, std::vector<SurfaceFace>& out) {
        for (size_t c = begin; c < end; ++c)
          for_each_surface_face_of(mesh, c, [&](Label m, const auto& corners, Label across) {
            out.push_back({m, corners, across});
          });
      });
}

}  // namespace

std::vector<MaterialSurface> material_surfaces(const TetMesh& mesh, int threads) {
  std::map<Label, MaterialSurface> by_material;
  uint32_t vertex_count = 0;
  MaterialSurface* last = nullptr;  // the surface of the face before (cells of one material
                                    // come in runs)
  for (const SurfaceFace& f : surface_faces(mesh, threads)) {
    if (!last || last->material != f.material) {
      last = &by_material[f.material];
      last->material = f.material;
    }
    last->faces.push_back(f.corners);
    last->across.push_back(f.across);
    for (uint32_t v : f.corners) vertex_count = std::max(vertex_count, v + 1);
  }
  std::vector<int32_t> local(vertex_count, -1);  // a frame vertex's index in the surface
  std::vector<MaterialSurface> out;
  for (auto& material : by_material) {
    MaterialSurface& s = material.second;  // (a lambda below takes it: no structured binding)
    // Renumber the frame's vertex indices into the surface's own 0..#SV-1, in their order (a
    // scan of the frame's vertices: cheaper than sorting the surface's).
    for (const auto& f : s.faces)
      for (uint32_t v : f) local[v] = 0;
    for (uint32_t v = 0; v < vertex_count; ++v)
      if (local[v] == 0) local[v] = int32_t(s.vertices.size()), s.vertices.push_back(v);
    for_each_index(s.faces.size(), threads, [&](size_t i) {
      for (auto& v : s.faces[i]) v = uint32_t(local[v]);
    });
    for (uint32_t v : s.vertices) local[v] = -1;
    out.push_back(std::move(s));
  }
  return out;
}

// A vertex touches two labels (the hull's outside as air) exactly when it is a corner of a
// surface face: its cells are joined across the faces at it (its star is a ball, or half of one
// on the hull), so a path between two cells of different labels crosses a face between two
// labels at it, a surface face of a material on one side; and a vertex on the hull face of a
// material cell touches that material and the outside. The others are floaters where they
// touch a material cell, else air only.
std::vector<VertexClass> classify_vertices(const TetMesh& mesh,
                                           const std::vector<MaterialSurface>& surfaces,
                                           size_t vertex_count, int threads) {
  std::vector<VertexClass> out(vertex_count, VertexClass::kAirOnly);
  for_each_index(mesh.size(), threads, [&](size_t c) {  // the same value from every thread
    if (mesh.labels[c] != kAir)
      for (uint32_t v : mesh.cells[c])
        std::atomic_ref<VertexClass>(out[v]).store(VertexClass::kFloater,
                                                   std::memory_order_relaxed);
  });
  for (const MaterialSurface& s : surfaces)
    for (uint32_t v : s.vertices) out[v] = VertexClass::kBorder;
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
