// libFuzzer target: the scene parser. Any bytes must give a Scene or an InputError: never a
// crash, a hang, or another exception.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "ddmesh/core/error.hpp"
#include "ddmesh/motion/motion.hpp"
#include "ddmesh/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto json = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) return 0;
  try {
    const ddmesh::Scene scene = ddmesh::parse_scene(json, "fuzz scene", "/nonexistent");
    ddmesh::make_motion(scene, "fuzz scene");
  } catch (const ddmesh::InputError&) {
  }
  return 0;
}
