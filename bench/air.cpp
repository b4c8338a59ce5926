#include "air.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/io/atomic_file.hpp"

namespace ddmesh {

namespace {

struct AirRow {
  std::string scene, air;
  int frames = 0;
  size_t cells0 = 0;
  double mean_cells = 0, seconds_a_frame = 0;
  double volume_kept = 0;  // the materials' volume at the last frame / at frame 0
  int64_t pieces = 0, most_pieces = 0;
  double crease_p99 = 0;  // the largest of the materials'
};

int64_t total_pieces(const std::map<Label, MaterialStats>& materials) {
  int64_t n = 0;
  for (const auto& [material, s] : materials) n += s.components;
  return n;
}

AirRow run_scene(const std::string& name, bool graded, const AirBenchOptions& o) {
  Scene scene = load_scene(name);
  scene.graded_air = graded;  // at the same spacing both ways, target_cells or not
  AirRow row{name, graded ? "graded" : "uniform", o.frames > 0 ? o.frames : scene.frames};
  SimulationSettings settings;  // as `ddmesh run` steps it
  settings.threads = o.threads;
  Simulation sim(scene, "bench air " + name, settings);
  row.cells0 = sim.frame().mesh.size();
  const std::map<Label, MaterialStats> first =
      material_stats(sim.frame().points.positions, sim.frame().mesh, sim.surfaces());
  const auto start = std::chrono::steady_clock::now();
  FrameMetrics m;
  for (int k = 1; k <= row.frames; ++k) {
    m = sim.step();
    row.mean_cells += double(m.cells) / row.frames;
    row.most_pieces = std::max(row.most_pieces, total_pieces(m.materials));
  }
  row.seconds_a_frame =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / row.frames;
  row.pieces = total_pieces(m.materials);
  double before = 0, after = 0;
  for (const auto& [material, s] : first) before += s.volume;
  for (const auto& [material, s] : m.materials) {
    after += s.volume;
    row.crease_p99 = std::max(row.crease_p99, s.crease_p99_deg);
  }
  row.volume_kept = before > 0 ? after / before : 0;
  return row;
}

}  // namespace

int bench_air(const AirBenchOptions& o) {
  std::vector<std::string> names = o.scenes;
  if (names.empty())
    for (const auto& [name, text] : builtin_scenes()) names.push_back(name);
  std::printf(
      "bench air: %d thread%s; volume: the materials' at the last frame as a share of "
      "frame 0's\n",
      o.threads, o.threads == 1 ? "" : "s");
  std::printf("%-22s %-8s %6s %9s %10s %9s %8s %7s %5s %9s %8s %8s\n", "scene", "air", "frames",
              "cells 0", "cells mean", "s/frame", "volume", "pieces", "most", "crease99", "cells",
              "time");
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& name : names) {
    const AirRow uniform = run_scene(name, false, o), graded = run_scene(name, true, o);
    for (const AirRow* r : {&uniform, &graded}) {
      const bool g = r == &graded;
      std::printf("%-22s %-8s %6d %9zu %10.0f %9.4f %7.2f%% %7lld %5lld %8.1f°", r->scene.c_str(),
                  r->air.c_str(), r->frames, r->cells0, r->mean_cells, r->seconds_a_frame,
                  100 * r->volume_kept, (long long)r->pieces, (long long)r->most_pieces,
                  r->crease_p99);
      if (g)
        std::printf(" %7.3fx %7.2fx\n", r->mean_cells / uniform.mean_cells,
                    uniform.seconds_a_frame / r->seconds_a_frame);
      else
        std::printf(" %8s %8s\n", "1", "1");
      std::fflush(stdout);
      out.push_back({{"scene", r->scene},
                     {"air", r->air},
                     {"threads", o.threads},
                     {"frames", r->frames},
                     {"cells0", r->cells0},
                     {"mean_cells", r->mean_cells},
                     {"seconds_a_frame", r->seconds_a_frame},
                     {"volume_kept", r->volume_kept},
                     {"pieces", r->pieces},
                     {"most_pieces", r->most_pieces},
                     {"crease_p99_deg", r->crease_p99}});
    }
  }
  std::printf(
      "cells: graded's mean cells over uniform's; time: uniform's seconds a frame over "
      "graded's (above 1: graded is faster)\n");
  if (!o.json.empty()) write_file_atomic(o.json, out.dump(2) + "\n");
  return 0;
}

}  // namespace ddmesh
