// ddmesh versus OpenVDB on the thesis' weathering cube: a unit cube weathers until its
// sphericity pi^(1/3) (6V)^(2/3) / A reaches a target, with
//   openvdb           a narrow-band level set at voxel size h (half width 3 voxels), repeated
//                     tools::LevelSetFilter::meanCurvature() steps (mean-curvature flow),
//                     sphericity from tools::levelSetArea / levelSetVolume every few steps;
//   ddmesh-normalize  ddmesh's weathering motion at spacing h, normalize mode;
//   ddmesh-erode      the same in erode mode;
// each timed on 1 and 2 threads in one process, printed as a table and written as JSON.
// ddmesh runs once per setting (weathering rate, air lattice spacing): by default the scene
// format's defaults (rate 0.2, lattice 3 h), labeled "scene defaults", and the setting tuned
// for this race (rate 0.5, lattice 6 h), labeled "tuned".
//
//   ddmesh_vs_openvdb [--h 0.03,0.02,0.015] [--threads 1,2] [--target 0.97]
//                     [--rate 0.2,0.5] [--lattice-spacing 3,6] [--json FILE]
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/LevelSetPlatonic.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "ddmesh/core/error.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/motion/weathering.hpp"
#include "ddmesh/sampling/sampling.hpp"
#include "ddmesh/scene/scene.hpp"
#include "heap.hpp"

namespace {

using Clock = std::chrono::steady_clock;

std::string number(const char* format, double value) {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

double sphericity(double volume, double area) {
  return std::cbrt(std::numbers::pi) * std::pow(6 * std::max(volume, 0.0), 2.0 / 3.0) / area;
}

// ddmesh's weathering rate and air lattice spacing (units of h).
struct Setting {
  double rate = ddmesh::WeatheringParams{}.rate;
  double lattice_spacing = ddmesh::Scene{}.lattice_spacing;
  std::string label() const {
    const Setting defaults;
    return rate == defaults.rate && lattice_spacing == defaults.lattice_spacing ? "scene defaults"
                                                                                : "tuned";
  }
};

struct Result {
  std::string method;
  double h = 0;
  int threads = 1;
  std::optional<Setting> setting;  // ddmesh's; none for openvdb
  double seconds = 0;
  int steps = 0;
  double final_volume = 0, final_sphericity = 0;
  bool reached = false;
  size_t size = 0;         // surface points (ddmesh) or active voxels (openvdb) at the end
  bool all_closed = true;  // ddmesh: every surface closed in every frame
};

Result run_openvdb(double h, int threads, double target, int check_every, int max_steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  Result r{"openvdb", h, threads};
  const auto start = Clock::now();
  auto grid = openvdb::tools::createLevelSetCube<openvdb::FloatGrid>(1.0f, openvdb::Vec3f(0.0f),
                                                                     float(h), 3.0f);
  openvdb::tools::LevelSetFilter<openvdb::FloatGrid> filter(*grid);
  for (r.steps = 0; r.steps < max_steps;) {
    for (int k = 0; k < check_every; ++k) filter.meanCurvature();
    r.steps += check_every;
    r.final_volume = openvdb::tools::levelSetVolume(*grid);
    r.final_sphericity = sphericity(r.final_volume, openvdb::tools::levelSetArea(*grid));
    if (r.final_sphericity >= target) {
      r.reached = true;
      break;
    }
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  r.size = grid->activeVoxelCount();
  return r;
}

Result run_ddmesh(double h, int threads, const std::string& mode, const Setting& setting,
                  double target, int max_frames) {
  Result r{"ddmesh-" + mode, h, threads, setting};
  const nlohmann::json scene_json = {
      {"name", "weathering_cube"},
      {"spacing", h},
      {"domain_margin", 0.3},
      {"lattice_spacing", setting.lattice_spacing},
      {"objects", {{{"shape", "box"}, {"size", {1, 1, 1}}, {"material", 1}}}},
      {"motion", {{"type", "weathering"}, {"mode", mode}, {"rate", setting.rate}}}};
  const auto start = Clock::now();
  const ddmesh::Scene scene = ddmesh::parse_scene(scene_json, "vs_openvdb cube");
  ddmesh::SimulationSettings settings;  // as `ddmesh run` steps it: the default locator
  settings.threads = threads;
  ddmesh::Simulation sim(scene, "vs_openvdb cube", settings);
  ddmesh::FrameMetrics m = sim.measure();
  for (r.steps = 0; r.steps < max_frames;) {
    m = sim.step();
    ++r.steps;
    for (const auto& [material, s] : m.materials) r.all_closed = r.all_closed && s.closed;
    if (!m.materials.count(1)) break;  // worn away
    const auto& s = m.materials.at(1);
    r.final_volume = s.volume;
    r.final_sphericity = sphericity(s.volume, s.area);
    r.size = size_t(s.vertices);
    if (r.final_sphericity >= target) {
      r.reached = true;
      break;
    }
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  ddmesh::keep_freed_memory_for_reuse();  // as the ddmesh program does
  CLI::App app{
      "ddmesh versus OpenVDB: a unit cube weathering until its sphericity reaches a target"};
  std::vector<double> hs{0.03, 0.02, 0.015};
  std::vector<int> threads{1, 2};
  double target = 0.97;
  std::vector<double> rates{Setting{}.rate, 0.5};
  std::vector<double> lattices{Setting{}.lattice_spacing, 6};
  int check_every = 5;
  std::string json_path;
  app.add_option("--h", hs, "voxel size and point spacing, comma-separated")->delimiter(',');
  app.add_option("--threads", threads, "thread counts, comma-separated")->delimiter(',');
  app.add_option("--target", target, "the sphericity to reach (0.806 is the cube's)");
  app.add_option("--rate", rates,
                 "ddmesh's weathering rates, in units of h a frame (<= 0.5), comma-separated; "
                 "the k-th goes with the k-th --lattice-spacing")
      ->delimiter(',');
  app.add_option("--lattice-spacing", lattices,
                 "ddmesh's air lattice spacings, in units of h, comma-separated")
      ->delimiter(',');
  app.add_option("--check-every", check_every, "OpenVDB steps between sphericity checks");
  app.add_option("--json", json_path, "write the results here");
  CLI11_PARSE(app, argc, argv);
  if (rates.size() != lattices.size()) {
    std::fprintf(stderr,
                 "ddmesh_vs_openvdb: --rate has %zu values and --lattice-spacing %zu: give one "
                 "lattice spacing per rate\n",
                 rates.size(), lattices.size());
    return 2;
  }
  std::vector<Setting> settings;
  for (size_t k = 0; k < rates.size(); ++k) settings.push_back({rates[k], lattices[k]});
  openvdb::initialize();
  nlohmann::json results = nlohmann::json::array();
  std::printf("%-17s %7s %7s %5s %7s %9s %7s %10s %10s %8s %10s\n", "method", "h", "threads",
              "rate", "lattice", "seconds", "steps", "volume", "sphericity", "reached", "size");
  try {
    for (double h : hs)
      for (int t : threads) {
        // OpenVDB's explicit flow needs steps of order h^2: allow plenty.
        const int max_steps = int(40.0 / (h * h) / 100) * 5 + 50;
        std::vector<Result> rows{run_openvdb(h, t, target, check_every, max_steps)};
        for (const Setting& setting : settings)
          for (const char* mode : {"normalize", "erode"})
            // Frames of at most rate h: allow plenty at the slowest rate.
            rows.push_back(run_ddmesh(h, t, mode, setting, target, int(50 / h)));
        for (const Result& r : rows) {
          const std::string rate = r.setting ? number("%.2f", r.setting->rate) : "-";
          const std::string lattice = r.setting ? number("%.1f", r.setting->lattice_spacing) : "-";
          std::printf("%-17s %7.4f %7d %5s %7s %9.3f %7d %10.4f %10.4f %8s %10zu  %s%s\n",
                      r.method.c_str(), r.h, r.threads, rate.c_str(), lattice.c_str(), r.seconds,
                      r.steps, r.final_volume, r.final_sphericity, r.reached ? "yes" : "no", r.size,
                      r.setting ? r.setting->label().c_str() : "",
                      r.all_closed ? "" : "  (a surface opened)");
          std::fflush(stdout);
          nlohmann::json row = {{"method", r.method},
                                {"h", r.h},
                                {"threads", r.threads},
                                {"seconds", r.seconds},
                                {"steps", r.steps},
                                {"final_volume", r.final_volume},
                                {"final_sphericity", r.final_sphericity},
                                {"reached", r.reached},
                                {"size", r.size},
                                {"all_closed", r.all_closed}};
          if (r.setting) {
            row["rate"] = r.setting->rate;
            row["lattice_spacing"] = r.setting->lattice_spacing;
            row["setting"] = r.setting->label();
          }
          results.push_back(row);
        }
      }
  } catch (const ddmesh::InputError& e) {
    std::fprintf(stderr, "ddmesh_vs_openvdb: %s\n", e.what());
    return 2;
  }
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << nlohmann::json{{"target_sphericity", target},
                          {"scene_defaults",
                           {{"rate", Setting{}.rate},
                            {"lattice_spacing", Setting{}.lattice_spacing}}},
                          {"results", results}}
               .dump(2)
        << "\n";
    if (!out) {
      std::fprintf(stderr, "ddmesh_vs_openvdb: %s: cannot write\n", json_path.c_str());
      return 2;
    }
  }
  return 0;
}
