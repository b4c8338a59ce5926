#include "side_by_side.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/memory.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/locate/relabel.hpp"
#include "ddmesh/motion/velocity_field.hpp"
#include "ddmesh/remesh/bowyer_watson.hpp"
#include "ddmesh/remesh/delaunay.hpp"
#include "ddmesh/remesh/local_update.hpp"
#include "ddmesh/scene/scene.hpp"

namespace ddmesh {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// The scene with its spacing scaled so that frame 0 has about `cells` cells, and its motion's
// steps with it, so that its points move as many spacings a frame as in the scene (and take as
// many frames to meet): a step of more than 0.75 lattice spacings is refused (max_step). A
// collision's velocities and a rigid motion's rotation and translation a frame are scaled
// by the spacing's ratio, a velocity field's time a frame too; jitter and weathering rates
// are in units of h already. With `air` ("": the scene's), that air lattice.
Scene scaled_scene(const std::string& name, double cells, const std::string& air) {
  const Scene scene = load_scene(name);
  nlohmann::json json = scene.source;
  json.erase("spacing");
  json["target_cells"] = cells;
  if (!air.empty()) json["air"] = air;
  Scene scaled = parse_scene(json, name);
  const double ratio = scaled.spacing / scene.spacing;
  if (!json.contains("motion") || ratio == 1) return scaled;
  nlohmann::json& motion = json["motion"];
  const std::string type = motion.value("type", "");
  const auto scale = [&](const char* key) {
    if (!motion.contains(key)) return;
    if (motion[key].is_array())
      for (auto& x : motion[key]) x = x.get<double>() * ratio;
    else
      motion[key] = motion[key].get<double>() * ratio;
  };
  if (type == "collision") {
    for (auto& v : motion["velocities"])
      for (auto& x : v) x = x.get<double>() * ratio;
  } else if (type == "rigid") {
    scale("rotate_deg_per_frame");
    scale("translate_per_frame");
  } else if (type == "velocity_field") {
    motion["dt"] =
        ratio * velocity_field_params(scene, JsonReader(scene.source["motion"], name)).dt;
  } else {
    return scaled;
  }
  return parse_scene(json, name);
}

void write_json(const std::string& path, const nlohmann::json& j) {
  if (path.empty()) return;
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  if (!out) throw InputError(path + ": cannot write the benchmark JSON");
}

}  // namespace

namespace {

// The median seconds of triangulating the points without and with CGAL's Delaunay hierarchy.
std::pair<double, double> remesh_seconds(const std::vector<Vec3>& positions, int repeat) {
  std::vector<double> compact_s, hierarchy_s;
  for (int r = 0; r < repeat; ++r) {
    auto t0 = Clock::now();
    delaunay_tetrahedralize(positions, false);
    compact_s.push_back(seconds_since(t0));
    t0 = Clock::now();
    delaunay_tetrahedralize(positions, true);
    hierarchy_s.push_back(seconds_since(t0));
  }
  return {median(compact_s), median(hierarchy_s)};
}

// What every locator relabels: the old frame, the new frame's queries and near vertices.
struct RelabelWork {
  const Frame& old;
  const std::vector<Vec3>& queries;
  const std::vector<int32_t>& near;
  double hierarchy_extra;  // what the hierarchy adds to the remesh: the cgal locator's build
  double floor_s;          // the queries alone
};

// One locator on t threads, R runs (median): its row of the table, printed and as JSON.
// `reference` and `cgal_total` are the cgal row's, set when name is "cgal".
nlohmann::json locator_row(const std::string& name, int t, const RelabelWork& w,
                           const BenchOptions& o, std::vector<Label>& reference,
                           double& cgal_total) {
  std::vector<double> build_runs, query_runs;
  LocateCounters stats;
  std::vector<Label> labels;
  size_t memory = 0;
  // One locator rebuilt every run, as in the frame loop (its arrays keep their memory).
  auto locator = make_locator(name, o.grid_density);
  for (int r = 0; r < o.repeat; ++r) {
    auto t0 = Clock::now();
    locator->build(w.old.points.positions, w.old.mesh, t);
    build_runs.push_back(name == "cgal" ? w.hierarchy_extra : seconds_since(t0));
    stats = LocateCounters{};
    t0 = Clock::now();
    labels = relabel(*locator, w.old.mesh.labels, w.queries, w.near, t, &stats);
    query_runs.push_back(seconds_since(t0));
    memory = locator->memory_bytes();
  }
  const double build = median(build_runs), query = median(query_runs), total = build + query;
  if (name == "cgal") {
    reference = labels;
    cgal_total = total;
  }
  size_t differ = 0;
  for (size_t c = 0; c < labels.size(); ++c) differ += labels[c] != reference[c];
  const double per_q = double(w.queries.size());
  nlohmann::json r = {{"locator", name},
                      {"threads", t},
                      {"build_s", build},
                      {"query_s", query},
                      {"total_s", total},
                      {"ns_per_query", 1e9 * total / per_q},
                      {"memory_bytes", memory},
                      {"speedup_vs_cgal", cgal_total / total},
                      {"multiple_of_floor", total / w.floor_s},
                      {"labels_differing_from_cgal", differ}};
  // CGAL's own orientation tests are not counted.
  r["inside_tests_per_query"] =
      name == "cgal" ? nlohmann::json(nullptr) : nlohmann::json(double(stats.inside_tests) / per_q);
  const bool walks = name == "walk" || name == "region";
  if (walks) r["walk_steps_per_query"] = double(stats.walk_steps) / per_q;
  r["labeled_by_region_fraction"] = double(stats.by_region) / per_q;
  std::printf("%-7s %9.4f %9.4f %9.4f %8.1f %8s %7s %7.1f%% %9.1f %8.2fx %7.2fx %6zu\n",
              name.c_str(), build, query, total, 1e9 * total / per_q,
              name == "cgal"
                  ? "-"
                  : std::to_string(double(stats.inside_tests) / per_q).substr(0, 6).c_str(),
              walks ? std::to_string(double(stats.walk_steps) / per_q).substr(0, 5).c_str() : "-",
              100.0 * double(stats.by_region) / per_q, double(memory) / 1e6, cgal_total / total,
              total / w.floor_s, differ);
  return r;
}

}  // namespace

int bench_relabel(const BenchOptions& o) {
  const Scene scene = scaled_scene(o.scene, o.cells, o.air);
  std::printf("scene %s, %s air, spacing %.5g: frame 0 and %d warm-up frame%s...\n",
              scene.name.c_str(), scene.graded_air ? "graded" : "uniform", scene.spacing, o.warmup,
              o.warmup == 1 ? "" : "s");
  std::fflush(stdout);
  // Frame 0's samples lie on the surfaces, an atypical start: the measured step is the one
  // after `warmup` frames of the cgal pipeline, with the scene's resampling as `ddmesh run`.
  SimulationSettings settings;
  settings.threads = 2;
  settings.locator = "cgal";
  Simulation warm(scene, o.scene, settings);
  for (int k = 0; k < o.warmup; ++k) warm.step();
  const Frame& old = warm.frame();
  NextFrame next = warm.move();
  warm.remesh(next);
  const PointSet& points = next.frame.points;
  const TetMesh& mesh = next.frame.mesh;
  const auto [compact_s, hierarchy_s] = remesh_seconds(points.positions, o.repeat);
  const double hierarchy_extra = std::max(0.0, hierarchy_s - compact_s);
  const size_t queries = mesh.size();
  const auto near =
      near_old_vertices(mesh, old_indices(old.points, points), 2);  // for walk-lagrange

  std::vector<std::string> names = o.locators;
  if (names.empty()) {
    names = locator_names();
    if (queries > 30000) std::erase(names, "brute");  // a scan of every cell per query
  }
  // cgal first: every other row is compared with it.
  names.erase(std::remove(names.begin(), names.end(), "cgal"), names.end());
  names.insert(names.begin(), "cgal");

  nlohmann::json results = nlohmann::json::array();
  std::map<int, double> floor_by_threads;
  std::printf(
      "old frame %zu cells, new frame %zu cells; remesh %.3f s compact, %.3f s with "
      "hierarchy (median of %d)\n",
      old.mesh.size(), queries, compact_s, hierarchy_s, o.repeat);
  for (int t : o.threads) {
    std::vector<double> floor_runs;
    std::vector<Vec3> q;
    for (int r = 0; r < o.repeat; ++r) {
      const auto t0 = Clock::now();
      q = reverse_advected_circumcenters(points.positions, next.previous, mesh, t);
      floor_runs.push_back(seconds_since(t0));
    }
    const double floor_s = median(floor_runs);
    floor_by_threads[t] = floor_s;
    std::printf(
        "\n%d thread%s; floor (reverse-advected circumcenters alone) %.4f s, %.1f ns "
        "a cell\n",
        t, t == 1 ? "" : "s", floor_s, 1e9 * floor_s / double(queries));
    std::printf("%-7s %9s %9s %9s %8s %8s %7s %8s %9s %9s %8s %6s\n", "locator", "build_s",
                "query_s", "total_s", "ns/query", "tests/q", "steps/q", "region", "memory_MB",
                "vs_cgal", "x_floor", "differ");
    std::vector<Label> reference;
    double cgal_total = 0;
    const RelabelWork work{old, q, near, hierarchy_extra, floor_s};
    for (const std::string& name : names)
      results.push_back(locator_row(name, t, work, o, reference, cgal_total));
  }
  std::printf("\ncgal build_s: the extra remesh time the Delaunay hierarchy costs (%.3f s).\n",
              hierarchy_extra);
  nlohmann::json out = {{"scene", scene.name},
                        {"air", scene.graded_air ? "graded" : "uniform"},
                        {"warmup_frames", o.warmup},
                        {"spacing", scene.spacing},
                        {"cells", old.mesh.size()},
                        {"queries", queries},
                        {"points", points.size()},
                        {"repeat", o.repeat},
                        {"remesh_compact_s", compact_s},
                        {"remesh_hierarchy_s", hierarchy_s},
                        {"floor_s", floor_by_threads.begin()->second},
                        {"results", results}};
  for (const auto& [t, f] : floor_by_threads) out["floor_s_by_threads"][std::to_string(t)] = f;
  write_json(o.json, out);
  return 0;
}

int bench_frame(const BenchOptions& o) {
  const Scene scene = scaled_scene(o.scene, o.cells, o.air);
  std::vector<std::string> names = o.locators;
  if (names.empty()) {
    // Every locator but the scan (too slow at these sizes) and walk-lagrange (never in the
    // frame comparison).
    names = locator_names();
    std::erase(names, "brute");
    std::erase(names, "walk-lagrange");
  }
  names.erase(std::remove(names.begin(), names.end(), "cgal"), names.end());
  names.insert(names.begin(), "cgal");  // the pipeline every ratio is quoted against
  nlohmann::json results = nlohmann::json::array();
  std::printf("scene %s, %s air, spacing %.5g, %d frames a run, median per frame\n",
              scene.name.c_str(), scene.graded_air ? "graded" : "uniform", scene.spacing, o.frames);
  std::printf("%-7s %7s %8s %8s %8s %8s %8s %8s %8s %9s\n", "locator", "threads", "motion",
              "remesh", "build", "relabel", "repair", "surface", "frame_s", "relabel%");
  for (int t : o.threads) {
    for (const std::string& name : names) {
      // The pipeline of `ddmesh run` with this locator (resampling, both repairs).
      SimulationSettings settings;
      settings.threads = t;
      settings.locator = name;
      settings.grid_density = o.grid_density;
      Simulation sim(scene, o.scene, settings);
      std::map<std::string, std::vector<double>> steps;
      size_t cells = 0;
      for (int f = 0; f < o.frames; ++f) {
        const FrameMetrics m = sim.step();
        cells = m.cells;
        for (const auto& [stage, field] : StepTimings::kStages)
          if (field != &StepTimings::output) steps[stage].push_back(m.timings.*field);
        steps["frame"].push_back(m.timings.total());
      }
      nlohmann::json r = {{"locator", name}, {"threads", t}, {"cells", cells}};
      for (const auto& [k, v] : steps) r[k + "_s"] = median(v);
      const double share = (r["locator_build_s"].get<double>() + r["relabel_s"].get<double>()) /
                           r["frame_s"].get<double>();
      r["relabel_share"] = share;
      std::printf("%-7s %7d %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %8.1f%%\n", name.c_str(), t,
                  r["motion_s"].get<double>(), r["remesh_s"].get<double>(),
                  r["locator_build_s"].get<double>(), r["relabel_s"].get<double>(),
                  r["repair_s"].get<double>(), r["surface_s"].get<double>(),
                  r["frame_s"].get<double>(), 100 * share);
      std::fflush(stdout);
      results.push_back(r);
    }
  }
  // Peak memory of the whole process (the high-water mark over every run above; run one
  // locator with --locators to see its own), per cell of a frame.
  size_t max_cells = 0;
  for (const auto& r : results) max_cells = std::max(max_cells, r["cells"].get<size_t>());
  const double peak = double(peak_resident_bytes());
  std::printf("peak RSS %.0f MiB: %.0f bytes per cell (old and new frame together)\n",
              peak / (1 << 20), max_cells ? peak / double(max_cells) : 0.0);
  nlohmann::json stages = nlohmann::json::array();  // the steps each result has, STEP_s, in order
  for (const auto& [stage, field] : StepTimings::kStages)
    if (field != &StepTimings::output) stages.push_back(stage);
  write_json(o.json, {{"scene", scene.name},
                      {"air", scene.graded_air ? "graded" : "uniform"},
                      {"spacing", scene.spacing},
                      {"frames", o.frames},
                      {"stages", stages},
                      {"peak_rss_bytes", peak},
                      {"peak_bytes_per_cell", max_cells ? peak / double(max_cells) : 0.0},
                      {"results", results}});
  return 0;
}

namespace {

struct RemeshTimes {
  double serial = 0, local = 0;
  double bowyer_watson = 0;         // the serial rebuild by bowyer_watson_tetrahedralize
  bool bowyer_watson_same = false;  // its arrays are CGAL's
  std::map<int, double> parallel;   // by thread count
  LocalUpdateStats stats;
  RemeshParts local_parts;  // the last local update's time by part
  bool identical = false;   // the local update's arrays are the serial rebuild's
};

// The next frame's points triangulated by a serial and a parallel rebuild and by the local
// update of the current frame (forced: the cavity may be any size), R times each.
RemeshTimes time_remesh(const Frame& old, const NextFrame& next, const PointLocator& locator,
                        const BenchOptions& o) {
  const auto& P = next.frame.points.positions;
  RemeshTimes t;
  std::vector<double> serial, local;
  Tetrahedralization rebuilt;
  std::optional<Tetrahedralization> updated;
  for (int r = 0; r < o.repeat; ++r) {
    auto t0 = Clock::now();
    rebuilt = delaunay_tetrahedralize(P);
    serial.push_back(seconds_since(t0));
    t0 = Clock::now();
    updated = local_delaunay_update(old.points.positions, old.mesh, P,
                                    old_indices(old.points, next.frame.points),
                                    cell_finder(locator), 1.0, t.stats);
    local.push_back(seconds_since(t0));
  }
  t.serial = median(serial);
  t.local = median(local);
  std::vector<double> flat;
  for (int r = 0; r < o.repeat; ++r) {
    const auto t0 = Clock::now();
    const Tetrahedralization b = bowyer_watson_tetrahedralize(P);
    flat.push_back(seconds_since(t0));
    t.bowyer_watson_same = b.kept == rebuilt.kept && b.mesh.cells == rebuilt.mesh.cells &&
                           b.mesh.neighbors == rebuilt.mesh.neighbors;
  }
  t.bowyer_watson = median(flat);
  if (updated) t.local_parts = updated->parts;
  t.identical = updated && updated->kept == rebuilt.kept &&
                updated->mesh.cells == rebuilt.mesh.cells &&
                updated->mesh.neighbors == rebuilt.mesh.neighbors;
  for (int threads : o.threads) {
    std::vector<double> runs;
    for (int r = 0; r < o.repeat; ++r) {
      const auto t0 = Clock::now();
      delaunay_tetrahedralize_parallel(P, threads);
      runs.push_back(seconds_since(t0));
    }
    t.parallel[threads] = median(runs);
  }
  return t;
}

}  // namespace

int bench_remesh(const BenchOptions& o) {
  const Scene scene = scaled_scene(o.scene, o.cells, o.air);
  SimulationSettings settings;
  settings.threads = 2;
  Simulation sim(scene, o.scene, settings);
  auto locator = make_locator("region");
  std::printf("scene %s, %s air, spacing %.5g: %d consecutive frames, medians of %d runs\n",
              scene.name.c_str(), scene.graded_air ? "graded" : "uniform", scene.spacing, o.frames,
              o.repeat);
  std::printf("%5s %9s %9s %9s", "frame", "points", "cells", "serial_s");
  for (int t : o.threads) std::printf("   par%d_s  x", t);
  std::printf("  %9s %4s %4s", "bowyer_s", "x", "same");
  std::printf(" %9s %7s %7s %6s %6s %27s %s\n", "local_s", "x", "kept", "dead%", "rounds",
              "cavity/tri/splice/canon_s", "identical");
  nlohmann::json results = nlohmann::json::array();
  for (int f = 0; f < o.frames; ++f) {
    NextFrame next = sim.move();
    locator->build(sim.frame().points.positions, sim.frame().mesh, 2);
    const RemeshTimes t = time_remesh(sim.frame(), next, *locator, o);
    const double dead = double(t.stats.dead_cells) / double(sim.frame().mesh.size());
    const double kept = t.stats.new_cells ? double(t.stats.kept_cells) / t.stats.new_cells : 0;
    std::printf("%5d %9zu %9zu %9.3f", sim.index() + 1, next.frame.points.size(), t.stats.new_cells,
                t.serial);
    nlohmann::json parallel = nlohmann::json::object();
    for (const auto& [threads, s] : t.parallel) {
      std::printf(" %8.3f %4.2f", s, t.serial / s);
      parallel[std::to_string(threads)] = s;
    }
    std::printf("  %9.3f %4.2f %4s", t.bowyer_watson, t.serial / t.bowyer_watson,
                t.bowyer_watson_same ? "yes" : "NO");
    const RemeshParts& p = t.local_parts;
    std::printf(" %9.3f %7.2f %7.4f %6.2f %6d  %6.3f/%6.3f/%6.3f/%6.3f %s%s\n", t.local,
                t.serial / t.local, kept, 100 * dead, t.stats.rounds, p.cavity, p.triangulate,
                p.splice, p.canonical,
                !t.stats.fallback.empty() ? "gave up: "
                : t.identical             ? "yes"
                                          : "NO",
                t.stats.fallback.c_str());
    std::fflush(stdout);
    results.push_back({{"frame", sim.index() + 1},
                       {"points", next.frame.points.size()},
                       {"cells", t.stats.new_cells},
                       {"serial_s", t.serial},
                       {"parallel_s", parallel},
                       {"bowyer_watson_s", t.bowyer_watson},
                       {"bowyer_watson_identical", t.bowyer_watson_same},
                       {"local_s", t.local},
                       {"local_speedup", t.serial / t.local},
                       {"cells_kept", kept},
                       {"dead_share", dead},
                       {"dead_cells", t.stats.dead_cells},
                       {"rounds", t.stats.rounds},
                       {"local_parts_s",
                        {{"cavity", p.cavity},
                         {"triangulate", p.triangulate},
                         {"splice", p.splice},
                         {"canonical", p.canonical}}},
                       {"fallback", t.stats.fallback},
                       {"identical", t.identical}});
    sim.remesh(next);
    sim.relabel(next);
    sim.repair(next);
    sim.advance(std::move(next));
  }
  write_json(o.json, {{"scene", scene.name},
                      {"air", scene.graded_air ? "graded" : "uniform"},
                      {"spacing", scene.spacing},
                      {"results", results}});
  return 0;
}

namespace {

// Bytes allocated by a vector.
template <typename T>
size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

int bench_memory(const BenchOptions& o) {
  const Scene scene = scaled_scene(o.scene, o.cells, o.air);
  const int threads = o.threads.empty() ? 1 : o.threads.back();
  SimulationSettings settings;  // as `ddmesh run` steps it
  settings.threads = threads;
  std::printf("bench memory %s: spacing %g, %d frames, %d thread%s\n", scene.name.c_str(),
              scene.spacing, o.frames, threads, threads == 1 ? "" : "s");
  std::printf("%-24s %8s %12s %12s %9s %9s\n", "stage", "cells", "RSS before", "peak", "peak B/c",
              "RSS B/c");
  nlohmann::json stages = nlohmann::json::array();
  size_t cells = 0;
  const auto measure = [&](const std::string& name, auto&& stage) {
    const size_t before = resident_bytes();
    reset_peak_resident_bytes();
    stage();
    const size_t after = resident_bytes(), peak = peak_resident_bytes();
    const double c = double(std::max<size_t>(cells, 1));
    std::printf("%-24s %8zu %9.0f MiB %9.0f MiB %9.1f %9.1f\n", name.c_str(), cells,
                double(before) / (1 << 20), double(peak) / (1 << 20), double(peak) / c,
                double(after) / c);
    std::fflush(stdout);
    stages.push_back({{"stage", name},
                      {"cells", cells},
                      {"rss_before", before},
                      {"peak", peak},
                      {"rss_after", after}});
  };
  std::optional<Simulation> sim;
  measure("frame 0", [&] {
    sim.emplace(scene, "bench memory " + scene.name, settings);
    cells = sim->frame().mesh.size();
  });
  for (int k = 1; k <= o.frames; ++k) {
    NextFrame next;
    const std::string f = "frame " + std::to_string(k) + ": ";
    measure(f + "motion", [&] { next = sim->move(); });
    measure(f + "remesh", [&] { sim->remesh(next); });
    measure(f + "relabel", [&] { sim->relabel(next); });
    measure(f + "repair", [&] { sim->repair(next); });
    measure(f + "surface", [&] { sim->advance(std::move(next)); });
    cells = sim->frame().mesh.size();
  }
  // The arrays the last frame holds, per cell.
  const Frame& frame = sim->frame();
  size_t surface = 0;
  for (const MaterialSurface& s : sim->surfaces())
    surface += bytes(s.vertices) + bytes(s.faces) + bytes(s.across);
  const std::vector<std::pair<std::string, size_t>> arrays = {
      {"cells (4 x uint32)", bytes(frame.mesh.cells)},
      {"neighbors (4 x int32)", bytes(frame.mesh.neighbors)},
      {"labels (int32)", bytes(frame.mesh.labels)},
      {"positions (3 x double)", bytes(frame.points.positions)},
      {"ids, object, flags, durability", bytes(frame.points.ids) + bytes(frame.points.object) +
                                             bytes(frame.points.flags) +
                                             bytes(frame.points.durability)},
      {"previous positions", bytes(sim->previous_positions())},
      {"surfaces", surface}};
  std::printf("\n%-32s %10s %8s\n", "the last frame's arrays", "MiB", "B/cell");
  nlohmann::json held = nlohmann::json::object();
  size_t total = 0;
  for (const auto& [name, b] : arrays) {
    std::printf("%-32s %10.1f %8.1f\n", name.c_str(), double(b) / (1 << 20),
                double(b) / double(cells));
    held[name] = b;
    total += b;
  }
  const size_t rss = resident_bytes();
  std::printf("%-32s %10.1f %8.1f\n", "together", double(total) / (1 << 20),
              double(total) / double(cells));
  std::printf("%-32s %10.1f %8.1f\n", "resident (the heap kept for reuse)", double(rss) / (1 << 20),
              double(rss) / double(cells));
  write_json(o.json, {{"scene", scene.name},
                      {"spacing", scene.spacing},
                      {"threads", threads},
                      {"cells", cells},
                      {"stages", stages},
                      {"arrays", held}});
  return 0;
}

}  // namespace ddmesh
