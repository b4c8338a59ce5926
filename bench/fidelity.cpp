#include "fidelity.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <tuple>

#include "ddmesh/core/error.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/io/atomic_file.hpp"
#include "ddmesh/io/png.hpp"
#include "ddmesh/motion/velocity_field.hpp"
#include "ddmesh/run/frame_writers.hpp"
#include "ddmesh/surface/fidelity.hpp"
#include "openvdb_advection.hpp"

namespace ddmesh {

namespace {

// One method's run on one thread count.
struct FidelityRow {
  std::string method;
  int threads = 1;
  double seconds = 0;
  SurfaceFidelity half, end;  // at T/2 and T
  int64_t most_pieces = 0;    // ddmesh: the most pieces of any frame (-1: not measured)
  int64_t least_faces = -1;   // ddmesh: the fewest faces of a piece in any frame (-1: ditto)
  std::vector<TriangleSurface> pictured;  // the surfaces at T/2 and T
};

// The test's scene (its built-in one, or o.scene's), at spacing h and `frames` frames a
// period (0: the scene's), with `air` ("": the scene's).
Scene test_scene(const FidelityOptions& o, const std::string& air = "") {
  const Scene given = load_scene(o.scene.empty() ? o.test : o.scene);
  nlohmann::json j = given.source;
  if (o.h > 0) j["spacing"] = o.h;
  if (o.frames > 0) j["frames"] = o.frames;
  if (!air.empty()) j["air"] = air;
  Scene s = parse_scene(j, o.scene.empty() ? o.test : o.scene);
  if (s.objects.size() != 1 || !s.motion.is_object() ||
      s.motion.value("type", "") != "velocity_field")
    throw InputError((o.scene.empty() ? o.test : o.scene) + ": bench " + o.test +
                     " needs one object and a velocity_field motion");
  return s;
}

// The frame's surfaces as `ddmesh run` writes them (surface_mesh), without their colors.
TriangleSurface surface_of(const Scene& scene, const Frame& frame,
                           const std::vector<MaterialSurface>& surfaces) {
  ColoredTriangleMesh m = surface_mesh(scene, frame, surfaces, {});
  return {std::move(m.vertices), std::move(m.faces)};
}

FidelityRow run_ddmesh(const Scene& scene, int threads, const std::string& air) {
  FidelityRow row{air.empty() ? "ddmesh" : "ddmesh " + air, threads};
  const auto start = std::chrono::steady_clock::now();
  SimulationSettings settings;  // as `ddmesh run` steps it
  settings.threads = threads;
  Simulation sim(scene, "bench " + scene.name, settings);
  const Solid& exact = *scene.objects[0].solid;
  for (int k = 1; k <= scene.frames; ++k) {
    const FrameMetrics m = sim.step();
    int64_t pieces = 0;
    for (const auto& [material, s] : m.materials) {
      pieces += s.components;
      if (s.components > 0 && (row.least_faces < 0 || s.smallest_piece_faces < row.least_faces))
        row.least_faces = s.smallest_piece_faces;
    }
    row.most_pieces = std::max(row.most_pieces, pieces);
    if (k == scene.frames / 2 || k == scene.frames) {
      row.pictured.push_back(surface_of(scene, sim.frame(), sim.surfaces()));
      (k == scene.frames ? row.end : row.half) =
          surface_fidelity(row.pictured.back().vertices, row.pictured.back().faces, exact);
    }
  }
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

std::optional<FidelityRow> run_openvdb(const Scene& scene, int threads) {
  const VelocityFieldParams field =
      velocity_field_params(scene, JsonReader(scene.motion, scene.name + ": motion"));
  const Solid& exact = *scene.objects[0].solid;
  const auto run = openvdb_advection(exact, scene.spacing, field, scene.frames,
                                     {scene.frames / 2, scene.frames}, threads);
  if (!run) return std::nullopt;
  FidelityRow row{"openvdb", threads, run->seconds};
  row.most_pieces = row.least_faces = -1;
  row.half = surface_fidelity(run->surfaces[0].vertices, run->surfaces[0].faces, exact);
  row.end = surface_fidelity(run->surfaces[1].vertices, run->surfaces[1].faces, exact);
  row.pictured = run->surfaces;
  return row;
}

// The surfaces at T/2 and T, a row a method, one picture, each numbered with its frame.
void write_pictures(const std::string& path, const Scene& scene,
                    const std::vector<const FidelityRow*>& rows) {
  const int w = 640, hgt = 480;
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi = -lo;  // the surfaces' box, a tenth larger
  for (const FidelityRow* r : rows)
    for (const TriangleSurface& s : r->pictured)
      for (const Vec3& v : s.vertices) lo = min(lo, v), hi = max(hi, v);
  if (!(lo.x <= hi.x)) std::tie(lo, hi) = std::tuple(scene.domain_box()[0], scene.domain_box()[1]);
  const Vec3 margin = 0.1 * (hi - lo);
  const Camera camera = Camera::framing({lo - margin, hi + margin}, w, hgt);
  std::vector<std::vector<uint8_t>> pictures;
  std::vector<long> frames;  // each picture's frame: T/2, then T
  for (const FidelityRow* r : rows)
    for (const TriangleSurface& s : r->pictured) {
      frames.push_back(frames.size() % 2 == 0 ? scene.frames / 2 : scene.frames);
      ColoredTriangleMesh mesh;
      mesh.vertices = s.vertices;
      mesh.faces = s.faces;
      const std::array<uint8_t, 3> color = r->method != "openvdb"
                                               ? std::array<uint8_t, 3>{217, 140, 77}
                                               : std::array<uint8_t, 3>{120, 150, 200};
      mesh.colors.assign(s.vertices.size(), color);
      mesh.materials.assign(s.faces.size(), 1);
      pictures.push_back(render(mesh, camera));
    }
  int sw = 0, sh = 0;
  const auto sheet = contact_sheet(pictures, frames, w, hgt, 2, 1, sw, sh);
  write_file_atomic(path, encode_png(sheet, sw, sh));
}

nlohmann::json to_json(const SurfaceFidelity& f, double exact_volume, double h) {
  return {{"volume_share", f.volume / exact_volume},
          {"rms_distance_h", f.rms_distance / h},
          {"max_distance_h", f.max_distance / h},
          {"pieces", f.pieces},
          {"stray_face_share", f.stray_share()},
          {"crease_p99_deg", f.crease_p99_deg},
          {"faces", f.faces}};
}

}  // namespace

int bench_fidelity(const FidelityOptions& o) {
  std::vector<Scene> scenes;  // ddmesh's: the scene's air, or each of o.air
  for (const std::string& air : o.air.empty() ? std::vector<std::string>{""} : o.air)
    scenes.push_back(test_scene(o, air));
  const Scene& scene = scenes.front();
  const double h = scene.spacing, exact_volume = scene.objects[0].solid->volume();
  std::printf("bench %s: h %g, %d frames (T/2 at frame %d), exact volume %.6g\n", o.test.c_str(), h,
              scene.frames, scene.frames / 2, exact_volume);
  if (o.openvdb && !have_openvdb())
    std::printf(
        "(no OpenVDB row: this ddmesh was built without OpenVDB; scripts/setup.sh --bench "
        "installs libopenvdb-dev, then rebuild)\n");
  std::printf("%-14s %7s %9s %9s %8s %8s %7s %6s %6s %9s %9s %9s\n", "method", "threads", "vol T/2",
              "vol T", "rms (h)", "max (h)", "pieces", "most", "least", "stray T/2", "crease99",
              "seconds");
  std::vector<FidelityRow> rows;
  nlohmann::json out = nlohmann::json::array();
  for (int t : o.threads) {
    std::vector<FidelityRow> these;
    for (size_t k = 0; k < scenes.size(); ++k)
      these.push_back(run_ddmesh(scenes[k], t, o.air.empty() ? "" : o.air[k]));
    if (o.openvdb)
      if (auto r = run_openvdb(scene, t)) these.push_back(std::move(*r));
    for (const FidelityRow& r : these) {
      const auto text = [](int64_t n) { return n < 0 ? std::string("-") : std::to_string(n); };
      std::printf("%-14s %7d %8.2f%% %8.2f%% %8.2f %8.2f %7lld %6s %6s %8.3f%% %8.1f° %9.2f\n",
                  r.method.c_str(), r.threads, 100 * r.half.volume / exact_volume,
                  100 * r.end.volume / exact_volume, r.end.rms_distance / h, r.end.max_distance / h,
                  (long long)r.end.pieces, text(r.most_pieces).c_str(), text(r.least_faces).c_str(),
                  100 * r.half.stray_share(), r.end.crease_p99_deg, r.seconds);
      std::fflush(stdout);
      out.push_back({{"method", r.method},
                     {"threads", r.threads},
                     {"seconds", r.seconds},
                     {"most_pieces", r.most_pieces},
                     {"least_piece_faces", r.least_faces},
                     {"half", to_json(r.half, exact_volume, h)},
                     {"end", to_json(r.end, exact_volume, h)}});
      rows.push_back(r);
    }
  }
  // The first row of a method (on `threads` threads, when given).
  const auto by = [&](const char* method, int threads = 0) -> const FidelityRow* {
    for (const FidelityRow& r : rows)
      if (r.method == method && (threads == 0 || r.threads == threads)) return &r;
    return nullptr;
  };
  for (const FidelityRow& r : rows)
    if (r.method != "openvdb")
      if (const FidelityRow* v = by("openvdb", r.threads))
        std::printf("%s's time on %d thread%s: %.2fx OpenVDB's\n", r.method.c_str(), r.threads,
                    r.threads == 1 ? "" : "s", r.seconds / v->seconds);
  if (!o.pictures.empty()) {
    std::filesystem::create_directories(o.pictures);
    std::vector<const FidelityRow*> pictured;
    pictured.push_back(&rows.front());  // ddmesh's first
    if (const FidelityRow* r = by("openvdb")) pictured.push_back(r);
    const std::string path = (std::filesystem::path(o.pictures) / (o.test + ".png")).string();
    write_pictures(path, scene, pictured);
    std::printf("pictures: %s (columns T/2, T; a row a method: %s)\n", path.c_str(),
                pictured.size() > 1 ? "ddmesh, OpenVDB" : "ddmesh");
  }
  if (!o.json.empty())
    write_file_atomic(o.json, nlohmann::json{{"test", o.test},
                                             {"h", h},
                                             {"frames", scene.frames},
                                             {"exact_volume", exact_volume},
                                             {"results", out}}
                                      .dump(2) +
                                  "\n");
  return 0;
}

}  // namespace ddmesh
