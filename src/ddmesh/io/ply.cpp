#include "ddmesh/io/ply.hpp"

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "ddmesh/io/atomic_file.hpp"

namespace ddmesh {

namespace {

template <typename T>
void put(std::string& out, T value) {
  static_assert(std::endian::native == std::endian::little, "PLY writer assumes little endian");
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

}  // namespace

std::string encode_ply(const ColoredTriangleMesh& mesh, const std::string& comment) {
  const size_t n = mesh.vertices.size();
  std::vector<Label> vertex_material(n, kAir);
  std::vector<uint8_t> seen(n, 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (uint32_t v : mesh.faces[f]) {
      if (seen[v] && vertex_material[v] != mesh.materials[f])
        throw std::logic_error("encode_ply: vertex " + std::to_string(v) +
                               " is on faces of two materials");
      vertex_material[v] = mesh.materials[f];
      seen[v] = 1;
    }
  const bool normals = !mesh.normals.empty(), ids = !mesh.ids.empty(),
             velocities = !mesh.velocities.empty();
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment " + comment +
                    "\nelement vertex " + std::to_string(n) +
                    "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int material\n";
  if (ids) out += "property uint id\n";
  if (velocities) out += "property float vx\nproperty float vy\nproperty float vz\n";
  out += "element face " + std::to_string(mesh.faces.size()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + n * (19 + 12 * normals + 4 * ids + 12 * velocities) +
              mesh.faces.size() * 13);
  const auto put_vec = [&](Vec3 v) {
    put(out, float(v.x));
    put(out, float(v.y));
    put(out, float(v.z));
  };
  for (size_t v = 0; v < n; ++v) {
    put_vec(mesh.vertices[v]);
    if (normals) put_vec(mesh.normals[v]);
    for (uint8_t c : mesh.colors[v]) put(out, c);
    put(out, int32_t(vertex_material[v]));
    if (ids) {
      if (mesh.ids[v] > UINT32_MAX)
        throw std::logic_error("encode_ply: point id " + std::to_string(mesh.ids[v]) +
                               " does not fit PLY's uint");
      put(out, uint32_t(mesh.ids[v]));
    }
    if (velocities) put_vec(mesh.velocities[v]);
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    put(out, uint8_t(3));
    for (uint32_t i : mesh.faces[f]) put(out, int32_t(i));
  }
  return out;
}

std::string encode_obj(const ColoredTriangleMesh& mesh, const std::string& comment) {
  std::string out = "# " + comment + "\n";
  char line[160];
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Vec3 p = mesh.vertices[v];
    const auto& c = mesh.colors[v];
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g %.4g %.4g %.4g\n", p.x, p.y, p.z,
                  c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    out += line;
  }
  const bool normals = !mesh.normals.empty();
  for (const Vec3& n : mesh.normals) {
    std::snprintf(line, sizeof line, "vn %.6g %.6g %.6g\n", n.x, n.y, n.z);
    out += line;
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (f == 0 || mesh.materials[f] != mesh.materials[f - 1])
      out += "g material_" + std::to_string(mesh.materials[f]) + "\n";
    const auto& t = mesh.faces[f];
    if (normals)
      std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", t[0] + 1, t[0] + 1, t[1] + 1,
                    t[1] + 1, t[2] + 1, t[2] + 1);
    else
      std::snprintf(line, sizeof line, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out += line;
  }
  return out;
}

void write_ply(const std::string& path, const ColoredTriangleMesh& mesh,
               const std::string& comment) {
  write_file_atomic(path, encode_ply(mesh, comment));
}

}  // namespace ddmesh
