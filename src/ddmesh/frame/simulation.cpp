#include "ddmesh/frame/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/memory.hpp"
#include "ddmesh/core/stopwatch.hpp"
#include "ddmesh/locate/relabel.hpp"
#include "ddmesh/remesh/delaunay.hpp"
#include "ddmesh/remesh/local_update.hpp"
#include "ddmesh/sampling/sampling.hpp"
#include "ddmesh/surface/faithfulness.hpp"
#include "ddmesh/surface/repair.hpp"
#include "ddmesh/surface/statistics.hpp"

namespace ddmesh {

namespace {

void check_moved(const MovedPoints& m) {
  const size_t n = m.points.size();
  if (!m.points.consistent() || m.previous.size() != n)
    throw std::logic_error("motion returned arrays of different lengths");
  uint64_t largest = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!is_finite(m.points.positions[i]) || !is_finite(m.previous[i]))
      throw std::runtime_error("motion moved point " + std::to_string(i) +
                               " to a non-finite position");
    if (m.points.ids[i] != kNewId) largest = std::max(largest, m.points.ids[i]);
  }
  // Ids are handed out in turn, so they are mostly below a few times the point count: one
  // flag each, else (a motion's own ids) sorted.
  bool twice = false;
  if (largest < 4 * uint64_t(n) + 1024) {
    std::vector<uint8_t> seen(largest + 1, 0);
    for (uint64_t id : m.points.ids)
      if (id != kNewId) twice |= seen[id], seen[id] = 1;
  } else {
    std::vector<uint64_t> ids;
    for (uint64_t id : m.points.ids)
      if (id != kNewId) ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    twice = std::adjacent_find(ids.begin(), ids.end()) != ids.end();
  }
  if (twice) throw std::logic_error("motion returned the same point id twice");
}

// The `cgal` locator (the Tychonievich & Jones pipeline) locates in the Delaunay hierarchy
// that its remesh keeps; every other locator indexes the flat arrays alone.
bool remesh_keeps_hierarchy(const std::string& locator) { return locator == "cgal"; }

// SimulationSettings::remesh: whether it asks for local updates.
bool local_remesh(const std::string& remesh) {
  if (remesh != "local" && remesh != "rebuild")
    throw InputError("remesh \"" + remesh + "\": expected \"local\" or \"rebuild\"");
  return remesh == "local";
}

// A local update gives up beyond this share of the old cells in its cavity as first found
// (twice it once the cavity is triangulated: local_delaunay_update): a full rebuild is then
// about as fast (bench remesh, 1 thread, against the serial rebuild: 12x at 0.17% of
// the cells (cube_weathering, 0.87 M cells), 3.3x at 4% (two_spheres_collision, 61 k), 2.0-2.3x
// at 6% (demo, 87 k), 2.1-2.2x at 15-19% (torus, 2.77 M), 1.5x at 25% (torus, 0.94 M) and
// 0.7x at 27% (demo, frame 1)).
constexpr double kLocalRemeshMaxShare = 0.25;

}  // namespace

double max_step(const Scene& scene) {
  return kMaxStepInLatticeSpacings * scene.lattice_spacing * scene.spacing;
}

double StepTimings::total() const {
  double sum = 0;
  for (const auto& [name, field] : kStages) sum += this->*field;
  return sum;
}

StepTimings& StepTimings::operator+=(const StepTimings& o) {
  for (const auto& [name, field] : kStages) this->*field += o.*field;
  return *this;
}

nlohmann::json StepTimings::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, field] : kStages) j[name] = this->*field;
  return j;
}

nlohmann::json StepTimings::stage_names() {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& stage : kStages) j.push_back(stage.first);
  return j;
}

nlohmann::json FrameMetrics::to_json() const {
  nlohmann::json mats = nlohmann::json::object();
  for (const auto& [m, s] : materials) {
    auto& j = mats[std::to_string(m)] = {{"volume", s.volume},
                                         {"area", s.area},
                                         {"components", s.components},
                                         {"euler_characteristic", s.euler_characteristic},
                                         {"closed", s.closed},
                                         {"pinched_vertices", s.pinched_vertices},
                                         {"faces", s.faces},
                                         {"vertices", s.vertices},
                                         {"largest_piece_faces", s.largest_piece_faces},
                                         {"smallest_piece_faces", s.smallest_piece_faces},
                                         {"crease_p99_deg", s.crease_p99_deg}};
    if (!s.closed && s.faces > 0)  // where to look: an edge not shared by two faces
      j["defect"] = {{"at", {s.defect.x, s.defect.y, s.defect.z}}, {"faces", s.defect_faces}};
  }
  nlohmann::json t = timings.to_json();
  t["total"] = timings.total();
  const uint64_t tests = locating.inside_tests;
  nlohmann::json j = {{"frame", frame},
                      {"vertices", vertices},
                      {"cells", cells},
                      {"timings_s", t},
                      {"queries", queries},
                      {"inside_tests", tests},
                      {"inside_tests_per_query", queries ? double(tests) / double(queries) : 0.0},
                      {"walk_steps", locating.walk_steps},
                      {"outside_queries", locating.outside},
                      {"merged_points", merged_points},
                      {"resample",
                       {{"inserted", resample.inserted},
                        {"merged", resample.merged},
                        {"floaters_removed", resample.floaters_removed},
                        {"lattice_removed", resample.lattice_removed},
                        {"lattice_restored", resample.lattice_restored}}},
                      {"repaired_cells", repaired_cells},
                      {"shard_cells", shard_cells},
                      {"gap_cells", gap_cells},
                      {"border_vertices", border_vertices},
                      {"floaters", floaters},
                      {"shared", shared},
                      {"remesh_mode", remesh_mode},
                      {"cells_kept", cells_kept},
                      {"remesh_parts_s",
                       {{"cavity", remesh_parts.cavity},
                        {"triangulate", remesh_parts.triangulate},
                        {"splice", remesh_parts.splice},
                        {"canonical", remesh_parts.canonical}}},
                      {"resident_bytes", resident_bytes},
                      {"materials", mats}};
  if (!remesh_fallback.empty()) j["remesh_fallback"] = remesh_fallback;
  if (identity_drift >= 0) j["identity_drift"] = identity_drift;
  j["substeps"] = substeps;
  return j;
}

namespace {

// Frame 0 from the scene's samples, each object's by darts or, where `refined`, by Delaunay
// refinement.
Frame sampled_frame(const Scene& scene, const std::vector<uint8_t>& refined, int threads,
                    bool keep_triangulation) {
  Frame f;
  f.points = sample_scene(scene, refined);
  Tetrahedralization t = frame_tetrahedralization(f.points.positions, keep_triangulation, threads);
  if (t.kept.size() < f.points.size()) f.points.keep_only(t.kept);
  f.mesh = std::move(t.mesh);
  f.mesh.labels = label_from_solids(f.points.positions, f.mesh, scene.objects, threads);
  repair_surface(f.points.positions, f.mesh, threads);
  return f;
}

}  // namespace

Frame initial_frame(const Scene& scene, int threads, bool keep_triangulation,
                    std::vector<ObjectSampling>* sampling) {
  const size_t n = scene.objects.size();
  std::vector<ObjectSampling> how(n);
  std::vector<uint8_t> refined(n, 0), checked(n, 0);  // checked: auto, by darts
  for (size_t o = 0; o < n; ++o) {
    const SceneObject& obj = scene.objects[o];
    if (obj.sampling == Sampling::kDelaunayRefinement) {
      refined[o] = 1;
    } else if (obj.sampling == Sampling::kAuto && !obj.solid->euler_characteristic()) {
      refined[o] = 1;
      how[o].why =
          "its solid's Euler characteristic is unknown (a mesh whose faces intersect), so a "
          "surface of darts could not be checked";
    } else {
      checked[o] = obj.sampling == Sampling::kAuto;
    }
  }
  Frame f = sampled_frame(scene, refined, threads, keep_triangulation);
  if (std::find(checked.begin(), checked.end(), 1) != checked.end()) {
    const auto surfaces = material_surfaces(f.mesh, threads);
    const auto stats = material_stats(f.points.positions, f.mesh, surfaces, {}, threads);
    bool again = false;
    for (size_t o = 0; o < n; ++o)
      if (checked[o]) {
        const std::string why = unfaithful_reason(scene, f, surfaces, stats, o);
        if (why.empty()) continue;
        refined[o] = 1;
        how[o].why = "darts gave a surface that is not faithful: " + why;
        again = true;
      }
    if (again) f = sampled_frame(scene, refined, threads, keep_triangulation);
  }
  for (size_t o = 0; o < n; ++o) how[o].refined = refined[o];
  if (sampling) *sampling = std::move(how);
  return f;
}

namespace {

// Frame 0 of the scene, its errors named after the scene file.
struct FrameZero {
  Frame frame;
  std::vector<ObjectSampling> sampling;
};
FrameZero scene_frame_zero(const Scene& scene, const std::string& origin,
                           const SimulationSettings& s) {
  check_threads(s.threads);
  try {
    FrameZero zero;
    zero.frame = initial_frame(scene, s.threads, remesh_keeps_hierarchy(s.locator), &zero.sampling);
    return zero;
  } catch (const InputError& e) {
    throw InputError(origin + ": the initial mesh: " + e.what());
  }
}

// Adds a substep's seconds and counts into the frame's metrics.
void add_counts(FrameMetrics& into, const FrameMetrics& part) {
  into.timings += part.timings;
  into.queries += part.queries;
  into.locating += part.locating;
  into.merged_points += part.merged_points;
  into.resample += part.resample;
  into.repaired_cells += part.repaired_cells;
  into.shard_cells += part.shard_cells;
  into.gap_cells += part.gap_cells;
  into.remesh_parts += part.remesh_parts;
}

// Builds a locator over frame 0; one that cannot be built (a grid too large for memory) is
// named by its settings.
void build_first(PointLocator& locator, const SimulationSettings& s, const Frame& frame) {
  try {
    locator.build(frame.points.positions, frame.mesh, s.threads);
  } catch (const InputError& e) {
    std::ostringstream what;
    what << "--locator " << s.locator;
    if (s.grid_density > 0) what << " --grid-density " << s.grid_density;
    what << ": " << e.what();
    throw InputError(what.str());
  }
}

// The scene's resampling, over its uniform or graded air lattice.
Resampler scene_resampler(const Scene& scene) {
  std::optional<GradedLattice> graded;
  if (scene.graded_air) graded.emplace(scene);
  return Resampler(scene.resample, scene.spacing, lattice_clearance(scene), std::move(graded));
}

}  // namespace

void check_threads(int threads) {
  if (threads < 1 || threads > kMaxThreads)
    throw InputError("threads must be from 1 to " + std::to_string(kMaxThreads) + ", got " +
                     std::to_string(threads));
}

// The parts in the order their errors are wanted: the motion's and the locator's (quick to
// check) before frame 0 is sampled.
struct Simulation::SceneParts {
  std::unique_ptr<Motion> motion;
  std::unique_ptr<PointLocator> locator;
  FrameZero zero;
};

Simulation::Simulation(const Scene& scene, const std::string& origin,
                       const SimulationSettings& settings, std::unique_ptr<Motion> motion)
    : Simulation(SceneParts{motion ? std::move(motion) : make_motion(scene, origin),
                            make_locator(settings.locator, settings.grid_density),
                            scene_frame_zero(scene, origin, settings)},
                 scene, settings) {}

Simulation::Simulation(SceneParts parts, const Scene& scene, const SimulationSettings& settings)
    : Simulation(std::move(parts.zero.frame), std::move(parts.motion), std::move(parts.locator),
                 settings.threads, scene_resampler(scene), true) {
  sampling_ = std::move(parts.zero.sampling);
  take_settings(scene, settings);
  build_first(*locator_, settings, frame_);
  located_ = &frame_;
}

void Simulation::take_settings(const Scene& scene, const SimulationSettings& settings) {
  local_remesh_ = local_remesh(settings.remesh.empty() ? scene.remesh : settings.remesh);
  max_step_ = max_step(scene);
  min_piece_faces_ = size_t(scene.resample.min_piece_faces);
  close_gaps_below_ = scene.resample.close_gaps_below * scene.spacing;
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
      hierarchy_(frame_.mesh.triangulation != nullptr),
      resampler_(std::move(resampler)) {
  check_threads(threads);
  if (initialize) motion_->initialize(frame_.points);
  surfaces_ = material_surfaces(frame_.mesh, threads_);
  for (uint64_t id : frame_.points.ids) next_id_ = std::max(next_id_, id + 1);
  previous_ = frame_.points.positions;
}

Simulation Simulation::resume(const Scene& scene, const std::string& scene_origin,
                              const SimulationSettings& settings, Checkpoint c,
                              const std::string& origin) {
  Tetrahedralization t = frame_tetrahedralization(
      c.points.positions, remesh_keeps_hierarchy(settings.locator), settings.threads);
  if (t.kept.size() != c.points.size() || t.mesh.size() != c.labels.size() ||
      cells_hash(t.mesh) != c.cells_hash)
    throw InputError(origin + ": the checkpoint's cells cannot be rebuilt as they were");
  Frame f;
  f.points = std::move(c.points);
  f.mesh = std::move(t.mesh);
  f.mesh.labels = std::move(c.labels);
  Resampler resampler = scene_resampler(scene);
  if (!scene.graded_air) resampler.restore_lattice_home(std::move(c.lattice_home));
  auto motion = make_motion(scene, scene_origin);
  try {
    motion->restore_state(c.motion_state);
  } catch (const InputError& e) {
    throw InputError(origin + ": the motion's state: " + e.what());
  }
  Simulation sim(std::move(f), std::move(motion),
                 make_locator(settings.locator, settings.grid_density), settings.threads,
                 std::move(resampler), false);
  sim.take_settings(scene, settings);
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

void Simulation::build_locator(StepTimings& timings) {
  if (located_ == &frame_) return;
  Stopwatch clock;
  locator_->build(frame_.points.positions, frame_.mesh, threads_);
  located_ = &frame_;
  timings.locator_build += clock.lap();
}

void Simulation::check_step(const MovedPoints& moved) const {
  size_t longest = 0;
  double step2 = -1;
  for (size_t i = 0; i < moved.points.size(); ++i) {
    const Vec3 d = moved.points.positions[i] - moved.previous[i];
    if (dot(d, d) > step2) step2 = dot(d, d), longest = i;
  }
  if (!(step2 > max_step_ * max_step_)) return;
  const auto position = [](Vec3 p) {
    std::ostringstream s;
    s << "(" << p.x << ", " << p.y << ", " << p.z << ")";
    return s.str();
  };
  std::ostringstream msg;
  msg << "frame " << index_ + 1 << ": the motion moved point " << moved.points.ids[longest]
      << " by " << std::sqrt(step2) << " in one frame, from " << position(moved.previous[longest])
      << " to " << position(moved.points.positions[longest])
      << ", more than the relabel can follow (" << max_step_ << ": " << kMaxStepInLatticeSpacings
      << " of the air lattice's spacing); move it in more, shorter frames";
  throw InputError(msg.str());
}

NextFrame Simulation::finish_motion(MovedPoints moved, StepTimings timings) {
  Stopwatch clock;
  check_moved(moved);
  check_step(moved);
  NextFrame next;
  if (resampler_)
    next.metrics.resample = resampler_->apply(frame_, surfaces_, *locator_, moved, threads_);
  for (uint64_t& id : moved.points.ids)
    if (id == kNewId) id = next_id_++;
  next.frame.points = std::move(moved.points);
  next.previous = std::move(moved.previous);
  next.metrics.timings = timings;
  next.metrics.timings.motion += clock.lap();
  return next;
}

MovedPoints Simulation::motion_part(double from, double to, StepTimings& timings) {
  build_locator(timings);
  Stopwatch clock;
  MovedPoints moved =
      motion_->advance({frame_, surfaces_, index_ + 1, &previous_, from, to, threads_});
  timings.motion += clock.lap();
  return moved;
}

NextFrame Simulation::move() {
  StepTimings t;
  MovedPoints moved = motion_part(0, 1, t);
  return finish_motion(std::move(moved), t);
}

int Simulation::substeps_for(const MovedPoints& moved) const {
  if (!motion_->divisible()) return 1;
  double step2 = 0;
  for (size_t i = 0; i < moved.points.size(); ++i) {
    const Vec3 d = moved.points.positions[i] - moved.previous[i];
    step2 = std::max(step2, dot(d, d));
  }
  // A tenth in hand: a curved path's part may be a little longer than its share of the chord.
  const double parts = std::ceil(std::sqrt(step2) / (0.9 * max_step_));
  return parts > 1 && parts <= kMaxSubsteps ? int(parts) : 1;
}

NextFrame Simulation::move_to(std::vector<Vec3> positions) {
  const PointSet& current = frame_.points;
  if (positions.size() != current.size())
    throw std::invalid_argument("positions: " + std::to_string(positions.size()) +
                                " points given, the frame has " + std::to_string(current.size()));
  for (size_t i = 0; i < positions.size(); ++i)
    if (!is_finite(positions[i]))
      throw std::invalid_argument("positions: point " + std::to_string(i) + " is not finite");
  StepTimings t;
  build_locator(t);
  Stopwatch clock;
  MovedPoints moved;
  moved.points = current;
  moved.points.positions = std::move(positions);
  moved.previous = current.positions;
  t.motion = clock.lap();
  return finish_motion(std::move(moved), t);
}

void Simulation::remesh(NextFrame& next) const {
  Stopwatch clock;
  PointSet& points = next.frame.points;
  std::optional<Tetrahedralization> local;
  if (local_remesh_ && !hierarchy_ && located_ == &frame_) {
    LocalUpdateStats stats;
    local = local_delaunay_update(frame_.points.positions, frame_.mesh, points.positions,
                                  old_indices(frame_.points, points), cell_finder(*locator_),
                                  kLocalRemeshMaxShare, stats, threads_);
    next.metrics.remesh_fallback = stats.fallback;
    if (local) next.metrics.cells_kept = double(stats.kept_cells) / double(stats.new_cells);
  }
  const double given_up = local ? 0 : clock.lap();  // a local update that fell back
  next.metrics.remesh_mode = local ? "local" : "rebuild";
  Tetrahedralization tet =
      local ? std::move(*local) : frame_tetrahedralization(points.positions, hierarchy_, threads_);
  next.metrics.remesh_parts = tet.parts;
  next.metrics.remesh_parts.cavity += given_up;
  next.metrics.merged_points = points.size() - tet.kept.size();
  if (next.metrics.merged_points) {
    points.keep_only(tet.kept);
    PointSet::KeepOnly{tet.kept}(next.previous);
  }
  next.frame.mesh = std::move(tet.mesh);
  next.metrics.timings.remesh += given_up + clock.lap();
}

void Simulation::relabel(NextFrame& next) const {
  Stopwatch clock;
  TetMesh& mesh = next.frame.mesh;
  mesh.labels = relabel_cells(*locator_, frame_, next.frame.points, next.previous, mesh, threads_,
                              next.metrics.locating);
  next.metrics.queries += mesh.size();
  next.metrics.timings.relabel += clock.lap();
}

void Simulation::repair(NextFrame& next) const {
  Stopwatch clock;
  if (close_gaps_below_ > 0)
    next.metrics.gap_cells +=
        close_thin_air(next.frame.points.positions, next.previous, next.frame.points.flags,
                       next.frame.mesh, close_gaps_below_, threads_);
  if (min_piece_faces_ > 0)
    next.metrics.shard_cells += remove_shards(next.frame.mesh, min_piece_faces_, threads_);
  next.metrics.repaired_cells +=
      repair_surface(next.frame.points.positions, next.frame.mesh, threads_);
  next.metrics.timings.repair += clock.lap();
}

FrameMetrics Simulation::advance(NextFrame next) {
  Stopwatch clock;
  frame_ = std::move(next.frame);
  previous_ = std::move(next.previous);
  located_ = nullptr;
  ++index_;
  surfaces_ = material_surfaces(frame_.mesh, threads_);
  FrameMetrics m = std::move(next.metrics);  // the stages' timings and counts
  measure_into(m);
  m.timings.surface += clock.lap();
  return m;
}

FrameMetrics Simulation::measure() const {
  FrameMetrics m;
  measure_into(m);
  return m;
}

void Simulation::measure_into(FrameMetrics& m) const {
  m.frame = index_;
  m.vertices = frame_.points.size();
  m.cells = frame_.mesh.size();
  m.materials = material_stats(frame_.points.positions, frame_.mesh, surfaces_, {}, threads_);
  m.border_vertices = m.floaters = m.shared = 0;
  for (VertexClass c : classify_vertices(frame_.mesh, surfaces_, frame_.points.size(), threads_)) {
    m.border_vertices += c == VertexClass::kBorder;
    m.floaters += c == VertexClass::kFloater;
  }
  for (uint8_t f : frame_.points.flags) m.shared += (f & kShared) != 0;
  m.resident_bytes = resident_bytes();
}

double Simulation::identity_drift() {
  StepTimings unused;
  build_locator(unused);
  LocateCounters counters;
  const auto labels = relabel_cells(*locator_, frame_, frame_.points, frame_.points.positions,
                                    frame_.mesh, threads_, counters);
  size_t differ = 0;
  for (size_t c = 0; c < labels.size(); ++c) differ += labels[c] != frame_.mesh.labels[c];
  return labels.empty() ? 0.0 : double(differ) / double(labels.size());
}

FrameMetrics Simulation::run_stages(NextFrame next) {
  remesh(next);
  relabel(next);
  repair(next);
  return advance(std::move(next));
}

FrameMetrics Simulation::step() {
  StepTimings t;
  MovedPoints moved = motion_part(0, 1, t);
  const int parts = substeps_for(moved);
  if (parts == 1) return run_stages(finish_motion(std::move(moved), t));
  return run_substeps(parts, t);
}

FrameMetrics Simulation::run_substeps(int parts, StepTimings timings) {
  // The state a refused substep puts back, so that a frame is refused or retried whole.
  const Frame saved_frame = frame_;
  const std::vector<Vec3> saved_previous = previous_;
  const std::optional<Resampler> saved_resampler = resampler_;
  const uint64_t saved_next_id = next_id_;
  const std::string saved_motion = motion_->save_state();
  for (;;) {
    try {
      return substeps(parts, timings);
    } catch (const InputError&) {
      frame_ = saved_frame;
      previous_ = saved_previous;
      resampler_ = saved_resampler;
      next_id_ = saved_next_id;
      motion_->restore_state(saved_motion);
      surfaces_ = material_surfaces(frame_.mesh, threads_);
      located_ = nullptr;
      // A part longer than its share of the chord (a path that speeds up): twice the parts.
      if (2 * parts > kMaxSubsteps) throw;
      parts *= 2;
    }
  }
}

FrameMetrics Simulation::substeps(int parts, StepTimings timings) {
  // Where each point was at the frame's start, by id; a point born in a substep, where it was
  // born (its previous position there).
  std::unordered_map<uint64_t, Vec3> start;
  start.reserve(frame_.points.size());
  for (size_t i = 0; i < frame_.points.size(); ++i)
    start.emplace(frame_.points.ids[i], frame_.points.positions[i]);
  FrameMetrics earlier;  // the substeps' before the last
  for (int k = 0;; ++k) {
    MovedPoints moved = motion_part(double(k) / parts, double(k + 1) / parts, timings);
    NextFrame next = finish_motion(std::move(moved), timings);
    timings = {};
    for (size_t i = 0; i < next.previous.size(); ++i)
      start.emplace(next.frame.points.ids[i], next.previous[i]);  // only the born are new
    remesh(next);
    relabel(next);
    repair(next);
    if (k + 1 == parts) {
      for (size_t i = 0; i < next.previous.size(); ++i)
        next.previous[i] = start.at(next.frame.points.ids[i]);
      add_counts(next.metrics, earlier);
      next.metrics.substeps = parts;
      return advance(std::move(next));
    }
    // The substep becomes the current state, not a frame: the index stays.
    Stopwatch clock;
    add_counts(earlier, next.metrics);
    frame_ = std::move(next.frame);
    previous_ = std::move(next.previous);
    located_ = nullptr;
    surfaces_ = material_surfaces(frame_.mesh, threads_);
    earlier.timings.surface += clock.lap();
  }
}

FrameMetrics Simulation::step(std::vector<Vec3> positions) {
  return run_stages(move_to(std::move(positions)));
}

}  // namespace ddmesh
