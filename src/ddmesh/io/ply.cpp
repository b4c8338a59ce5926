#include "ddmesh/io/ply.hpp"

#include <bit>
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
  std::vector<Label> vertex_material(mesh.vertices.size(), kAir);
  std::vector<uint8_t> seen(mesh.vertices.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (uint32_t v : mesh.faces[f]) {
      if (seen[v] && vertex_material[v] != mesh.materials[f])
        throw std::logic_error("encode_ply: vertex " + std::to_string(v) +
                               " is on faces of two materials");
      vertex_material[v] = mesh.materials[f];
      seen[v] = 1;
    }
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment " + comment +
                    "\nelement vertex " + std::to_string(mesh.vertices.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                    "property int material\nelement face " +
                    std::to_string(mesh.faces.size()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + mesh.vertices.size() * 19 + mesh.faces.size() * 13);
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    put(out, float(mesh.vertices[v].x));
    put(out, float(mesh.vertices[v].y));
    put(out, float(mesh.vertices[v].z));
    for (uint8_t c : mesh.colors[v]) put(out, c);
    put(out, int32_t(vertex_material[v]));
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
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (f == 0 || mesh.materials[f] != mesh.materials[f - 1])
      out += "g material_" + std::to_string(mesh.materials[f]) + "\n";
    const auto& t = mesh.faces[f];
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
