#include "ddmesh/simulation.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "ddmesh/delaunay.hpp"
#include "ddmesh/error.hpp"
#include "ddmesh/io/atomic_file.hpp"
#include "ddmesh/io/ply.hpp"
#include "ddmesh/io/png.hpp"
#include "ddmesh/io/vtu.hpp"
#include "ddmesh/relabel.hpp"
#include "ddmesh/shapes/sampling.hpp"

#ifndef DDMESH_VERSION
#define DDMESH_VERSION "unknown"
#endif

namespace ddmesh {

namespace {

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Keeps only the points at `kept` (increasing indices) in every per-point array.
template <typename T>
void keep_only(std::vector<T>& values, const std::vector<uint32_t>& kept) {
  for (size_t i = 0; i < kept.size(); ++i) values[i] = values[kept[i]];
  values.resize(kept.size());
}

void keep_only(PointSet& p, const std::vector<uint32_t>& kept) {
  keep_only(p.positions, kept);
  keep_only(p.ids, kept);
  keep_only(p.object, kept);
  keep_only(p.flags, kept);
  keep_only(p.durability, kept);
}

void check_moved(const MovedPoints& m) {
  const size_t n = m.points.positions.size();
  if (m.points.ids.size() != n || m.points.object.size() != n || m.points.flags.size() != n ||
      m.points.durability.size() != n || m.previous.size() != n)
    throw std::logic_error("motion returned arrays of different lengths");
  std::vector<uint64_t> ids;
  ids.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (!is_finite(m.points.positions[i]) || !is_finite(m.previous[i]))
      throw std::runtime_error("motion moved point " + std::to_string(i) +
                               " to a non-finite position");
    if (m.points.ids[i] != kNewId) ids.push_back(m.points.ids[i]);
  }
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
    throw std::logic_error("motion returned the same point id twice");
}

// The process's resident set (Linux: /proc/self/statm), 0 where it cannot be read.
size_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  size_t pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0;
  return pages_resident * size_t(sysconf(_SC_PAGESIZE));
}

}  // namespace

nlohmann::json FrameMetrics::to_json() const {
  nlohmann::json mats = nlohmann::json::object();
  for (const auto& [m, s] : materials) {
    auto& j = mats[std::to_string(m)] = {
        {"volume", s.volume},         {"area", s.area},
        {"components", s.components}, {"euler_characteristic", s.euler_characteristic},
        {"closed", s.closed},         {"pinched_vertices", s.pinched_vertices},
        {"faces", s.faces},           {"vertices", s.vertices}};
    if (!s.closed && s.faces > 0)  // where to look: an edge not shared by two faces
      j["defect"] = {{"at", {s.defect.x, s.defect.y, s.defect.z}}, {"faces", s.defect_faces}};
  }
  nlohmann::json j = {
      {"frame", frame},
      {"vertices", vertices},
      {"cells", cells},
      {"timings_s",
       {{"motion", timings.motion},
        {"remesh", timings.remesh},
        {"locator_build", timings.locator_build},
        {"relabel", timings.relabel},
        {"repair", timings.repair},
        {"surface", timings.surface},
        {"output", timings.output},
        {"total", timings.total()}}},
      {"queries", queries},
      {"inside_tests", inside_tests},
      {"inside_tests_per_query", queries ? double(inside_tests) / double(queries) : 0.0},
      {"walk_steps", walk_steps},
      {"outside_queries", outside_queries},
      {"merged_points", merged_points},
      {"resample",
       {{"inserted", resample.inserted},
        {"merged", resample.merged},
        {"floaters_removed", resample.floaters_removed},
        {"lattice_removed", resample.lattice_removed},
        {"lattice_restored", resample.lattice_restored}}},
      {"repaired_cells", repaired_cells},
      {"border_vertices", border_vertices},
      {"floaters", floaters},
      {"shared", shared},
      {"resident_bytes", resident_bytes},
      {"materials", mats}};
  if (identity_drift >= 0) j["identity_drift"] = identity_drift;
  return j;
}

std::vector<Vec3> unfaithful_samples(const Scene& scene, const Frame& f,
                                     const std::vector<MaterialSurface>& surfaces,
                                     const std::map<Label, MaterialStats>& stats, size_t object) {
  const Label material = scene.objects[object].material;
  for (size_t o = 0; o < scene.objects.size(); ++o)
    if (o != object && scene.objects[o].material == material) return {};
  const Solid& solid = *scene.objects[object].solid;
  const auto st = stats.find(material);
  if (st != stats.end() && st->second.closed &&
      st->second.euler_characteristic ==
          solid.euler_characteristic().value_or(st->second.euler_characteristic))
    return {};  // faithful
  std::vector<uint8_t> on_surface(f.points.size(), 0);
  for (const MaterialSurface& s : surfaces)
    if (s.material == material)
      for (uint32_t v : s.vertices) on_surface[v] = 1;
  // A sample is buried, and rightly off the surface, when the solid is on all six sides of
  // it (a face of a self-intersecting mesh inside another part of it).
  const double e = 0.25 * scene.spacing;
  auto buried = [&](Vec3 p) {
    for (int a = 0; a < 3; ++a)
      for (double s : {-e, e}) {
        Vec3 q = p;
        q[a] += s;
        if (solid.signed_distance(q) >= 0) return false;
      }
    return true;
  };
  std::vector<Vec3> lost;
  for (size_t v = 0; v < f.points.size(); ++v)
    if (f.points.object[v] == int32_t(object) && (f.points.flags[v] & ~kRefined) == 0 &&
        !on_surface[v] && !buried(f.points.positions[v]))
      lost.push_back(f.points.positions[v]);
  return lost;
}

Frame initial_frame(const Scene& scene, int threads, bool keep_triangulation) {
  Frame f;
  f.points = sample_scene(scene);
  Tetrahedralization t = delaunay_tetrahedralize(f.points.positions, keep_triangulation);
  if (t.kept.size() < f.points.size()) keep_only(f.points, t.kept);
  f.mesh = std::move(t.mesh);
  f.mesh.labels = label_from_solids(f.points.positions, f.mesh, scene.objects, threads);
  repair_surface(f.points.positions, f.mesh);
  return f;
}

Simulation::Simulation(Frame initial, std::unique_ptr<Motion> motion,
                       std::unique_ptr<PointLocator> locator, int threads,
                       std::optional<Resampler> resampler)
    : Simulation(std::move(initial), std::move(motion), std::move(locator), threads,
                 std::move(resampler), true) {}

Simulation::Simulation(Frame initial, std::unique_ptr<Motion> motion,
                       std::unique_ptr<PointLocator> locator, int threads,
                       std::optional<Resampler> resampler, bool initialize)
    : frame_(std::move(initial)),
      motion_(std::move(motion)),
      locator_(std::move(locator)),
      threads_(threads),
      resampler_(std::move(resampler)) {
  if (initialize) motion_->initialize(frame_.points);
  surfaces_ = material_surfaces(frame_.mesh);
  for (uint64_t id : frame_.points.ids) next_id_ = std::max(next_id_, id + 1);
  previous_ = frame_.points.positions;
}

Simulation Simulation::resume(Checkpoint c, std::unique_ptr<Motion> motion,
                              std::unique_ptr<PointLocator> locator, int threads,
                              std::optional<Resampler> resampler, const std::string& origin) {
  Tetrahedralization t =
      delaunay_tetrahedralize(c.points.positions, locator->needs_triangulation());
  if (t.kept.size() != c.points.size() || t.mesh.size() != c.labels.size() ||
      cells_hash(t.mesh) != c.cells_hash)
    throw InputError(origin + ": the checkpoint's cells cannot be rebuilt as they were");
  Frame f;
  f.points = std::move(c.points);
  f.mesh = std::move(t.mesh);
  f.mesh.labels = std::move(c.labels);
  if (resampler) resampler->restore_lattice_home(std::move(c.lattice_home));
  try {
    motion->restore_state(c.motion_state);
  } catch (const InputError& e) {
    throw InputError(origin + ": the motion's state: " + e.what());
  }
  Simulation sim(std::move(f), std::move(motion), std::move(locator), threads, std::move(resampler),
                 false);
  sim.index_ = c.frame;
  sim.next_id_ = c.next_id;
  sim.previous_ = std::move(c.previous);
  return sim;
}

Checkpoint Simulation::checkpoint(uint64_t scene_hash, std::vector<double> totals) const {
  Checkpoint c;
  c.scene_hash = scene_hash;
  c.frame = index_;
  c.next_id = next_id_;
  c.points = frame_.points;
  c.previous = previous_;
  c.labels = frame_.mesh.labels;
  c.cells_hash = cells_hash(frame_.mesh);
  if (resampler_) c.lattice_home = resampler_->lattice_home();
  c.totals = std::move(totals);
  c.motion_state = motion_->save_state();
  return c;
}

FrameMetrics Simulation::measure() {
  Stopwatch clock;
  FrameMetrics m;
  m.frame = index_;
  m.vertices = frame_.points.size();
  m.cells = frame_.mesh.size();
  surfaces_ = material_surfaces(frame_.mesh);
  m.materials = material_stats(frame_.points.positions, frame_.mesh, surfaces_);
  for (VertexClass c : classify_vertices(frame_.mesh, frame_.points.size())) {
    m.border_vertices += c == VertexClass::kBorder;
    m.floaters += c == VertexClass::kFloater;
  }
  for (uint8_t f : frame_.points.flags) m.shared += (f & kShared) != 0;
  m.resident_bytes = resident_bytes();
  m.timings.surface = clock.lap();
  return m;
}

double Simulation::identity_drift() {
  const auto& P = frame_.points.positions;
  locator_->build(P, frame_.mesh, threads_);
  const auto queries = reverse_advected_circumcenters(P, P, frame_.mesh, threads_);
  std::vector<int32_t> near;
  if (locator_->uses_near_vertex()) {
    std::vector<int32_t> same(P.size());
    std::iota(same.begin(), same.end(), 0);
    near = near_old_vertices(frame_.mesh, same, threads_);
  }
  const auto labels = relabel(*locator_, frame_.mesh.labels, queries, near, threads_, nullptr);
  size_t differ = 0;
  for (size_t c = 0; c < labels.size(); ++c) differ += labels[c] != frame_.mesh.labels[c];
  return labels.empty() ? 0.0 : double(differ) / double(labels.size());
}

FrameMetrics Simulation::step() {
  Stopwatch clock;
  StepTimings t;
  locator_->build(frame_.points.positions, frame_.mesh, threads_);
  t.locator_build = clock.lap();

  MovedPoints moved = motion_->advance({frame_, surfaces_, index_ + 1});
  check_moved(moved);
  ResampleStats resampled;
  if (resampler_) resampled = resampler_->apply(frame_, surfaces_, *locator_, moved);
  for (uint64_t& id : moved.points.ids)
    if (id == kNewId) id = next_id_++;
  t.motion = clock.lap();

  Tetrahedralization tet =
      delaunay_tetrahedralize(moved.points.positions, locator_->needs_triangulation());
  const size_t merged = moved.points.size() - tet.kept.size();
  if (merged) {
    keep_only(moved.points, tet.kept);
    keep_only(moved.previous, tet.kept);
  }
  t.remesh = clock.lap();

  RelabelStats stats;
  const auto queries =
      reverse_advected_circumcenters(moved.points.positions, moved.previous, tet.mesh, threads_);
  const auto near =
      locator_->uses_near_vertex()
          ? near_old_vertices(tet.mesh, old_indices(frame_.points, moved.points), threads_)
          : std::vector<int32_t>{};
  tet.mesh.labels = relabel(*locator_, frame_.mesh.labels, queries, near, threads_, &stats);
  t.relabel = clock.lap();
  const size_t repaired = repair_surface(moved.points.positions, tet.mesh);
  t.repair = clock.lap();

  frame_.points = std::move(moved.points);
  frame_.mesh = std::move(tet.mesh);
  previous_ = std::move(moved.previous);
  ++index_;
  FrameMetrics m = measure();
  m.timings.motion = t.motion;
  m.timings.remesh = t.remesh;
  m.timings.locator_build = t.locator_build;
  m.timings.relabel = t.relabel;
  m.queries = stats.queries;
  m.inside_tests = stats.inside_tests;
  m.walk_steps = stats.walk_steps;
  m.outside_queries = stats.outside;
  m.merged_points = merged;
  m.resample = resampled;
  m.repaired_cells = repaired;
  m.timings.repair = t.repair;
  return m;
}

namespace {

namespace fs = std::filesystem;

constexpr const char* kCheckpointFile = "checkpoint.ddmc";

std::array<uint8_t, 3> to_rgb8(const std::array<double, 3>& c) {
  std::array<uint8_t, 3> out;
  for (int i = 0; i < 3; ++i) out[i] = uint8_t(std::clamp(c[i], 0.0, 1.0) * 255.0 + 0.5);
  return out;
}

// The color of point v drawn on a face of `material`: its object's color when that object is
// of the material, magenta when it is shared (thesis Figure 25), else the material's.
std::array<uint8_t, 3> vertex_color(const Scene& scene, const PointSet& points, uint32_t v,
                                    Label material) {
  if (points.flags[v] & kShared) return {255, 0, 255};
  const int32_t o = points.object[v];
  const bool own = o >= 0 && scene.objects[o].material == material;
  return to_rgb8(own ? scene.objects[o].color : scene.material_color(material));
}

// All materials' surfaces in one mesh; a vertex on several surfaces is repeated, colored
// by the object that made it when that object is of the surface's material, magenta when it
// is shared.
ColoredTriangleMesh surface_mesh(const Scene& scene, const Frame& frame,
                                 const std::vector<MaterialSurface>& surfaces) {
  ColoredTriangleMesh out;
  for (const MaterialSurface& s : surfaces) {
    const uint32_t base = uint32_t(out.vertices.size());
    for (uint32_t v : s.vertices) {
      out.vertices.push_back(frame.points.positions[v]);
      out.colors.push_back(vertex_color(scene, frame.points, v, s.material));
    }
    for (const auto& f : s.faces) {
      out.faces.push_back({base + f[0], base + f[1], base + f[2]});
      out.materials.push_back(s.material);
    }
  }
  return out;
}

}  // namespace

Cutaway cutaway_mesh(const Scene& scene, const Frame& frame, Vec3 origin, Vec3 toward_eye) {
  const auto& cells = frame.mesh.cells;
  const auto& labels = frame.mesh.labels;
  const auto& pos = frame.points.positions;
  auto kept = [&](int32_t c) {
    if (c < 0 || labels[c] == kAir) return false;
    const auto& t = cells[c];
    const Vec3 centroid = 0.25 * (pos[t[0]] + pos[t[1]] + pos[t[2]] + pos[t[3]]);
    return dot(centroid - origin, toward_eye) < 0;
  };
  Cutaway out;
  for (size_t c = 0; c < cells.size(); ++c) {
    if (!kept(int32_t(c))) continue;
    for (int i = 0; i < 4; ++i) {
      const int32_t n = frame.mesh.neighbors[c][i];
      if (kept(n)) continue;
      const uint32_t base = uint32_t(out.mesh.vertices.size());
      for (int k = 1; k < 4; ++k) {
        const uint32_t v = cells[c][(i + k) % 4];
        out.mesh.vertices.push_back(pos[v]);
        out.mesh.colors.push_back(vertex_color(scene, frame.points, v, labels[c]));
      }
      out.mesh.faces.push_back({base, base + 1, base + 2});
      out.mesh.materials.push_back(labels[c]);
      out.cut.push_back(n >= 0 && labels[n] != kAir);  // towards a material cell: on the cut
    }
  }
  return out;
}

namespace {

// Makes `dir` ready for a run: created, or (with `force`) emptied of a previous ddmesh run's
// files. Refuses a folder that holds anything else.
void prepare_output_folder(const fs::path& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw InputError(dir.string() + ": exists and is not a folder");
    const bool empty = fs::is_empty(dir, ec);
    if (!empty && !fs::exists(dir / "run.json", ec))
      throw InputError(dir.string() +
                       ": folder is not empty and holds no ddmesh run; choose another --out");
    if (!empty && !force)
      throw InputError(dir.string() +
                       ": holds a previous ddmesh run; --force overwrites it, --resume goes on");
    for (const char* file : {"metrics.jsonl", "run.json", "series.pvd", kCheckpointFile})
      fs::remove(dir / file, ec);
    fs::remove_all(dir / "png", ec);
    fs::remove_all(dir / "frames", ec);
  }
  fs::create_directories(dir / "frames", ec);
  if (ec) throw InputError(dir.string() + ": cannot create output folder: " + ec.message());
  // Probe that the folder is writable before the first frame is computed.
  const fs::path probe = dir / ".ddmesh_write_test";
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw InputError(dir.string() + ": output folder is not writable");
  std::fclose(f);
  fs::remove(probe, ec);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot be read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The signal that asked the run to stop (SIGINT, SIGTERM), 0 while none has.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal) { g_stop_signal = signal; }

// A checkpoint's totals: the seconds of each step so far, then the run's wall seconds.
std::vector<double> totals_of(const StepTimings& t, double seconds) {
  return {t.motion, t.remesh, t.locator_build, t.relabel, t.repair, t.surface, t.output, seconds};
}

StepTimings timings_of(const std::vector<double>& v) {
  StepTimings t;
  if (v.size() == 8) {
    t.motion = v[0], t.remesh = v[1], t.locator_build = v[2], t.relabel = v[3];
    t.repair = v[4], t.surface = v[5], t.output = v[6];
  }
  return t;
}

// A progress bar with frames per second and time left on a terminal; a plain line per frame
// otherwise (a log, a pipe).
void report_progress(const FrameMetrics& m, int frames,
                     std::chrono::steady_clock::time_point start) {
  if (isatty(fileno(stdout))) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double fps = elapsed > 0 ? (m.frame + 1) / elapsed : 0;
    const int width = 30, done = frames > 0 ? width * m.frame / frames : width;
    std::printf("\r[%s%s] frame %d/%d  %zu cells  %.2f frames/s  %.0f s left   ",
                std::string(size_t(done), '#').c_str(),
                std::string(size_t(width - done), '.').c_str(), m.frame, frames, m.cells, fps,
                fps > 0 ? (frames - m.frame) / fps : 0.0);
    if (m.frame == frames) std::printf("\n");
  } else {
    std::printf("frame %d/%d  vertices %zu  cells %zu  %.3f s\n", m.frame, frames, m.vertices,
                m.cells, m.timings.total());
  }
  std::fflush(stdout);
}

std::string frame_file(int frame, const char* extension) {
  char name[40];
  std::snprintf(name, sizeof name, "frame_%05d.%s", frame, extension);
  return name;
}

}  // namespace

RunResult run_simulation(const Scene& scene, const std::string& origin, RunOptions options) {
  if (options.threads < 1) throw InputError("--threads must be at least 1");
  if (options.every < 1) throw InputError("--every must be at least 1");
  if (options.force && options.resume) throw InputError("--force and --resume: choose one");
  omp_set_num_threads(options.threads);
  const int frames = options.frames >= 0 ? options.frames : scene.frames;
  const int checkpoint_every =
      options.checkpoint_every >= 0 ? options.checkpoint_every : scene.checkpoint_every;
  const fs::path dir =
      options.out_dir.empty() ? fs::path("out") / scene.name : fs::path(options.out_dir);
  const fs::path checkpoint_path = dir / kCheckpointFile;
  const uint64_t fingerprint = scene_fingerprint(scene.source.dump());
  auto motion = make_motion(scene, origin);
  auto locator = make_locator(options.locator, options.grid_density);
  Resampler resampler(scene.resample, scene.spacing, lattice_clearance(scene));

  // The run's wall seconds: those before the checkpoint it resumed from, and this process's.
  const auto started = std::chrono::steady_clock::now();
  double seconds_before = 0;
  auto seconds = [&] {
    return seconds_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  std::optional<Simulation> sim;
  nlohmann::json run;
  StepTimings sum;
  if (options.resume) {
    std::error_code ec;
    if (!fs::exists(dir / "run.json", ec))
      throw InputError(dir.string() + ": holds no ddmesh run to resume");
    if (!fs::exists(checkpoint_path, ec))
      throw InputError(checkpoint_path.string() +
                       ": no checkpoint to resume from; run again with --force");
    Checkpoint c = decode_checkpoint(read_file(checkpoint_path), checkpoint_path.string());
    if (c.scene_hash != scene_fingerprint(scene.source.dump()))
      throw InputError(checkpoint_path.string() + ": was written by a run of another scene");
    if (c.frame > frames)
      throw InputError(checkpoint_path.string() + ": is of frame " + std::to_string(c.frame) +
                       ", after this run's last frame " + std::to_string(frames));
    try {
      run = nlohmann::json::parse(read_file(dir / "run.json"));
    } catch (const nlohmann::json::exception& e) {
      throw InputError((dir / "run.json").string() + ": not valid JSON: " + e.what());
    }
    sum = timings_of(c.totals);
    if (c.totals.size() == 8) seconds_before = c.totals[7];
    sim.emplace(Simulation::resume(std::move(c), std::move(motion), std::move(locator),
                                   options.threads, std::move(resampler),
                                   checkpoint_path.string()));
    // The metrics of the frames after the checkpoint are measured again.
    std::string kept;
    std::istringstream lines(read_file(dir / "metrics.jsonl"));
    for (std::string line; std::getline(lines, line);) {
      const auto j = nlohmann::json::parse(line, nullptr, false);
      if (!j.is_discarded() && j.contains("frame") && j["frame"].get<int>() <= sim->index())
        kept += line + "\n";
    }
    write_file_atomic((dir / "metrics.jsonl").string(), kept);
    run["status"] = "running";
    run["settings"]["frames"] = frames;
    run["resumed_from_frame"] = sim->index();
  } else {
    Frame first;
    try {
      first = initial_frame(scene, options.threads, locator->needs_triangulation());
    } catch (const InputError& e) {
      throw InputError(origin + ": the initial mesh: " + e.what());
    }
    // A locator that cannot be built (a grid too large for memory) fails here, before the
    // output folder exists; every step builds it again over its own frame.
    try {
      locator->build(first.points.positions, first.mesh, options.threads);
    } catch (const InputError& e) {
      std::ostringstream what;
      what << "--locator " << options.locator;
      if (options.grid_density > 0) what << " --grid-density " << options.grid_density;
      what << ": " << e.what();
      throw InputError(what.str());
    }
    sim.emplace(std::move(first), std::move(motion), std::move(locator), options.threads,
                std::move(resampler));
    prepare_output_folder(dir, options.force);
    run = {{"ddmesh_version", DDMESH_VERSION},
           {"scene", scene.source},
           {"scene_origin", origin},
           {"settings",
            {{"frames", frames},
             {"threads", options.threads},
             {"locator", options.locator},
             {"grid_density", options.grid_density},
             {"every", options.every},
             {"checkpoint_every", checkpoint_every},
             {"cutaway", options.cutaway},
             {"formats", nlohmann::json::array()},
             {"out", dir.string()}}},
           {"status", "running"}};
    if (options.ply) run["settings"]["formats"].push_back("ply");
    if (options.obj) run["settings"]["formats"].push_back("obj");
    if (options.vtu) run["settings"]["formats"].push_back("vtu");
    if (options.png) run["settings"]["formats"].push_back("png");
  }
  write_file_atomic((dir / "run.json").string(), run.dump(2) + "\n");

  const auto progress_clock = std::chrono::steady_clock::now();
  std::vector<std::pair<int, std::string>> series;
  for (int f = 0; options.resume && f <= sim->index(); ++f) {  // the VTU frames already written
    std::error_code ec;
    if (fs::exists(dir / "frames" / frame_file(f, "vtu"), ec))
      series.emplace_back(f, "frames/" + frame_file(f, "vtu"));
  }
  const Camera camera = Camera::framing(scene.domain_box(), 960, 720);
  if (options.png) fs::create_directories(dir / "png");
  auto finish_frame = [&](FrameMetrics m) {
    Stopwatch clock;
    if (m.frame % options.every == 0 || m.frame == frames) {
      const ColoredTriangleMesh surfaces = surface_mesh(scene, sim->frame(), sim->surfaces());
      if (options.ply)
        write_ply((dir / "frames" / frame_file(m.frame, "ply")).string(), surfaces,
                  "ddmesh " + scene.name + " frame " + std::to_string(m.frame));
      if (options.obj)
        write_file_atomic(
            (dir / "frames" / frame_file(m.frame, "obj")).string(),
            encode_obj(surfaces, "ddmesh " + scene.name + " frame " + std::to_string(m.frame)));
      if (options.png) {
        std::vector<uint8_t> picture;
        if (options.cutaway) {
          const Vec3 eye = -1.0 * camera.forward;
          const Cutaway view = cutaway_mesh(scene, sim->frame(), camera.center,
                                            Vec3{eye.x, eye.y, 0} / std::hypot(eye.x, eye.y));
          picture = render(view.mesh, camera, view.cut);
        } else {
          picture = render(surfaces, camera);
        }
        write_file_atomic((dir / "png" / frame_file(m.frame, "png")).string(),
                          encode_png(picture, camera.width, camera.height));
      }
      if (options.vtu) {
        const std::string name = frame_file(m.frame, "vtu");
        write_file_atomic((dir / "frames" / name).string(),
                          encode_vtu(sim->frame(), sim->previous_positions()));
        series.emplace_back(m.frame, "frames/" + name);
        write_file_atomic((dir / "series.pvd").string(), encode_pvd(series));
      }
    }
    m.timings.output = clock.lap();
    append_line((dir / "metrics.jsonl").string(), m.to_json().dump());
    sum.motion += m.timings.motion;
    sum.remesh += m.timings.remesh;
    sum.locator_build += m.timings.locator_build;
    sum.relabel += m.timings.relabel;
    sum.repair += m.timings.repair;
    sum.surface += m.timings.surface;
    sum.output += m.timings.output;
    if (!options.quiet) report_progress(m, frames, progress_clock);
  };

  auto write_checkpoint = [&] {
    write_file_atomic(checkpoint_path.string(),
                      encode_checkpoint(sim->checkpoint(fingerprint, totals_of(sum, seconds()))));
  };
  if (!options.resume) {
    FrameMetrics m0 = sim->measure();
    m0.identity_drift = sim->identity_drift();
    // An object too thin for the spacing comes out broken: say where, never silently.
    nlohmann::json warnings = nlohmann::json::array();
    auto warn = [&](const std::string& w) {
      std::fprintf(stderr, "ddmesh: warning: %s\n", w.c_str());
      warnings.push_back(w);
    };
    bool darts = false;  // some object sampled by darts: refinement is the way out
    for (const auto& o : scene.objects) darts = darts || !o.delaunay_refinement;
    const std::string too_thin =
        "; a part may be too thin for spacing " + std::to_string(scene.spacing) +
        (darts ? " (\"sampling\": \"delaunay_refinement\" samples an object where it is thin)"
               : "");
    for (const auto& [material, st] : m0.materials) {
      const std::string name = "material " + std::to_string(material);
      if (!st.closed) {
        char where[160];
        std::snprintf(where, sizeof where, "(%.4g, %.4g, %.4g), an edge of %lld faces", st.defect.x,
                      st.defect.y, st.defect.z, (long long)st.defect_faces);
        warn(name + ": the initial surface is not closed near " + where + too_thin);
        continue;
      }
      // With one object of the material, its topology is known: compare.
      const SceneObject* only = nullptr;
      size_t count = 0, index = 0;
      for (size_t o = 0; o < scene.objects.size(); ++o)
        if (scene.objects[o].material == material) {
          only = (++count == 1) ? &scene.objects[o] : nullptr;
          index = o;
        }
      // (unknown for a self-intersecting mesh: then nothing to compare).
      const int64_t expected =
          only ? only->solid->euler_characteristic().value_or(st.euler_characteristic)
               : st.euler_characteristic;
      const std::string pinched = st.pinched_vertices
                                      ? ", " + std::to_string(st.pinched_vertices) +
                                            " vertices where it pinches (two or more fans of faces)"
                                      : "";
      if (st.euler_characteristic != expected) {
        // Where: a sample the broken part left off the surface.
        const auto lost =
            unfaithful_samples(scene, sim->frame(), sim->surfaces(), m0.materials, index);
        char where[120] = "";
        if (!lost.empty())
          std::snprintf(where, sizeof where, " near (%.4g, %.4g, %.4g)", lost[0].x, lost[0].y,
                        lost[0].z);
        warn(name + ": the initial surface has Euler characteristic " +
             std::to_string(st.euler_characteristic) + " in " + std::to_string(st.components) +
             " pieces, its object " + std::to_string(expected) + pinched + where + too_thin);
      } else if (st.pinched_vertices) {
        warn(name + ": the initial surface is not a manifold" + pinched + too_thin);
      }
    }
    run["warnings"] = warnings;
    finish_frame(m0);
    if (checkpoint_every > 0) write_checkpoint();
  }
  g_stop_signal = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  while (sim->index() < frames) {
    finish_frame(sim->step());
    if (g_stop_signal) {  // asked to stop: this frame is written; keep it and say so
      write_checkpoint();
      run["status"] = "interrupted";
      write_file_atomic((dir / "run.json").string(), run.dump(2) + "\n");
      std::fprintf(stderr, "ddmesh: stopped after frame %d; --resume goes on\n", sim->index());
      return {dir.string(), 128 + int(g_stop_signal)};
    }
    if (checkpoint_every > 0 && sim->index() % checkpoint_every == 0) write_checkpoint();
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  const double steps = sum.motion + sum.remesh + sum.locator_build + sum.relabel;
  const double relabel_step = sum.locator_build + sum.relabel;  // the thesis' relabel step
  run["status"] = "complete";
  run["totals"] = {{"frames_written", frames + 1},
                   {"seconds", seconds()},
                   {"timings_s",
                    {{"motion", sum.motion},
                     {"remesh", sum.remesh},
                     {"locator_build", sum.locator_build},
                     {"relabel", sum.relabel},
                     {"repair", sum.repair},
                     {"surface", sum.surface},
                     {"output", sum.output}}},
                   {"relabel_share_of_frame", sum.total() > 0 ? relabel_step / sum.total() : 0.0},
                   {"relabel_share_of_steps", steps > 0 ? relabel_step / steps : 0.0}};
  write_file_atomic((dir / "run.json").string(), run.dump(2) + "\n");
  return {dir.string(), 0};
}

}  // namespace ddmesh
