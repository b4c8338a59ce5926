#include "collision.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/io/atomic_file.hpp"
#include "ddmesh/io/png.hpp"
#include "ddmesh/motion/collision.hpp"
#include "ddmesh/run/frame_writers.hpp"
#include "ddmesh/surface/fidelity.hpp"

namespace ddmesh {

namespace {

// One measured frame.
struct CollisionRow {
  int64_t frame = 0;
  double exact_volume = 0;
  SurfaceFidelity fidelity;
  int64_t fewest_faces = 0;  // of a piece
};

// The surfaces of up to 8 of the measured frames, evenly among them, each numbered.
void write_pictures(const std::string& path, const Scene& scene,
                    const std::vector<std::pair<int64_t, ColoredTriangleMesh>>& meshes) {
  const int w = 640, h = 480;
  const Camera camera = Camera::framing(scene.domain_box(), w, h, scene.view);
  std::vector<std::vector<uint8_t>> pictures;
  std::vector<long> frames;
  const size_t n = std::min<size_t>(8, meshes.size());
  for (size_t k = 0; k < n; ++k) {
    const auto& [frame, mesh] = meshes[n == 1 ? 0 : k * (meshes.size() - 1) / (n - 1)];
    pictures.push_back(render(mesh, camera));
    frames.push_back(long(frame));
  }
  int sw = 0, sh = 0;
  const auto sheet = contact_sheet(pictures, frames, w, h, 4, 1, sw, sh);
  write_file_atomic(path, encode_png(sheet, sw, sh));
}

nlohmann::json to_json(const CollisionRow& r, double h) {
  const SurfaceFidelity& f = r.fidelity;
  return {{"frame", r.frame},
          {"volume", f.volume},
          {"exact_volume", r.exact_volume},
          {"rms_distance_h", f.rms_distance / h},
          {"max_distance_h", f.max_distance / h},
          {"pieces", f.pieces},
          {"fewest_faces", r.fewest_faces},
          {"crease_p99_deg", f.crease_p99_deg},
          {"smooth_crease_p99_deg", f.smooth_crease_p99_deg},
          {"edge_share", f.edge_share}};
}

}  // namespace

int bench_collision(const CollisionBenchOptions& o) {
  Scene scene = load_scene(o.scene);
  if (o.frames > 0) scene.frames = o.frames;
  CollisionShape{scene, 0};  // refuses a scene that is not a collision of two objects
  const double h = scene.spacing, edge_band = 2 * h;
  std::printf("bench collision %s: h %g, %d frames, measured every %d\n", scene.name.c_str(), h,
              scene.frames, o.every);
  std::printf("%6s %9s %9s %7s %8s %8s %7s %6s %9s %9s %9s\n", "frame", "volume", "exact", "share",
              "rms (h)", "max (h)", "pieces", "least", "crease99", "smooth99", "at edges");
  SimulationSettings settings;  // as `ddmesh run` steps it
  settings.threads = o.threads;
  Simulation sim(scene, "bench collision " + scene.name, settings);
  std::vector<CollisionRow> rows;
  std::vector<std::pair<int64_t, ColoredTriangleMesh>> meshes;
  for (int64_t k = 0; k <= scene.frames; ++k) {
    const FrameMetrics m = k == 0 ? sim.measure() : sim.step();
    if (k % o.every != 0 && k != scene.frames) continue;
    const CollisionShape exact(scene, k);
    ColoredTriangleMesh mesh = surface_mesh(scene, sim.frame(), sim.surfaces(), {});
    CollisionRow r{k, exact.volume(h / 3)};
    r.fidelity = surface_fidelity(
        mesh.vertices, mesh.faces, [&](Vec3 p) { return exact.signed_distance(p); },
        [&](Vec3 p) { return exact.at_edge(p, edge_band); });
    r.fewest_faces = m.materials.empty() ? 0 : m.materials.begin()->second.smallest_piece_faces;
    const SurfaceFidelity& f = r.fidelity;
    std::printf("%6lld %9.4f %9.4f %6.2f%% %8.2f %8.2f %7lld %6lld %8.1f° %8.1f° %8.2f%%\n",
                (long long)k, f.volume, r.exact_volume, 100 * f.volume / r.exact_volume,
                f.rms_distance / h, f.max_distance / h, (long long)f.pieces,
                (long long)r.fewest_faces, f.crease_p99_deg, f.smooth_crease_p99_deg,
                100 * f.edge_share);
    std::fflush(stdout);
    rows.push_back(r);
    meshes.emplace_back(k, std::move(mesh));
  }
  if (!o.pictures.empty()) {
    std::filesystem::create_directories(o.pictures);
    const std::string path =
        (std::filesystem::path(o.pictures) / (scene.name + "_collision.png")).string();
    write_pictures(path, scene, meshes);
    std::printf("pictures: %s\n", path.c_str());
  }
  if (!o.json.empty()) {
    nlohmann::json out = nlohmann::json::array();
    for (const CollisionRow& r : rows) out.push_back(to_json(r, h));
    write_file_atomic(o.json, nlohmann::json{{"scene", scene.name},
                                             {"h", h},
                                             {"frames", scene.frames},
                                             {"edge_band_h", edge_band / h},
                                             {"results", out}}
                                      .dump(2) +
                                  "\n");
  }
  return 0;
}

}  // namespace ddmesh
