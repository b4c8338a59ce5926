// libFuzzer target: the mesh readers behind `ddmesh check` and mesh solids (CGAL's OFF, OBJ,
// STL and PLY readers, then ddmesh's checks). The first byte picks the format; the rest is
// the file. Any file must give a report (accepted or refused with a reason), never a crash.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "ddmesh/core/error.hpp"
#include "ddmesh/shapes/mesh_solid.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {"off", "obj", "stl", "ply"};
  const std::string path =
      "/tmp/ddmesh_fuzz_mesh_" + std::to_string(getpid()) + "." + kExtensions[data[0] % 4];
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try {
    ddmesh::check_mesh(path);
  } catch (const ddmesh::InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}
