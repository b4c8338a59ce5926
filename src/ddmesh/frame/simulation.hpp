// ddmesh: the frame loop of the thesis (chapter 3) as named stages: motion (with resampling),
// remesh, relabel, repair, surface. Simulation::step() runs them in that order; the command
// line's run, the benchmarks, the tests and the bindings all step the same Simulation.
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/io/checkpoint.hpp"
#include "ddmesh/locate/locator.hpp"
#include "ddmesh/motion/motion.hpp"
#include "ddmesh/remesh/delaunay.hpp"
#include "ddmesh/sampling/resample.hpp"
#include "ddmesh/scene/scene.hpp"
#include "ddmesh/surface/extraction.hpp"
#include "ddmesh/surface/statistics.hpp"

namespace ddmesh {

// Seconds each stage of a frame took.
struct StepTimings {
  double motion = 0, remesh = 0, locator_build = 0, relabel = 0, repair = 0, surface = 0,
         output = 0;

  // Every stage by its name in metrics.jsonl, in the order of a checkpoint's totals.
  static constexpr std::array<std::pair<const char*, double StepTimings::*>, 7> kStages{{
      {"motion", &StepTimings::motion},
      {"remesh", &StepTimings::remesh},
      {"locator_build", &StepTimings::locator_build},
      {"relabel", &StepTimings::relabel},
      {"repair", &StepTimings::repair},
      {"surface", &StepTimings::surface},
      {"output", &StepTimings::output},
  }};

  double total() const;
  StepTimings& operator+=(const StepTimings& o);
  nlohmann::json to_json() const;  // {stage: seconds}
  // The stages' names in order (run.json's "stages"; JSON objects lose their keys' order).
  static nlohmann::json stage_names();
};

// What one frame measured; one line of metrics.jsonl.
struct FrameMetrics {
  int frame = 0;
  size_t vertices = 0, cells = 0;
  StepTimings timings;
  uint64_t queries = 0;      // cells relabeled
  LocateCounters locating;   // the locator's work while relabeling
  size_t merged_points = 0;  // points the motion put onto another point, dropped
  ResampleStats resample;
  size_t repaired_cells = 0;  // cells relabeled by repair_surface
  size_t shard_cells = 0;     // cells relabeled by remove_shards
  size_t gap_cells = 0;       // air cells filled by close_thin_air
  size_t border_vertices = 0, floaters = 0, shared = 0;
  size_t resident_bytes = 0;  // the process's resident memory after the frame (0: unknown)
  std::map<Label, MaterialStats> materials;
  std::string remesh_mode;      // "local" (local_delaunay_update) or "rebuild"
  double cells_kept = 0;        // share of the cells a local update carried over (rebuild: 0)
  RemeshParts remesh_parts;     // the remesh's time by part (with a failed local update's in
                                // cavity)
  std::string remesh_fallback;  // why a local update gave up and rebuilt, if it did
  double identity_drift = -1;   // frame 0: share of cells relabeled differently by the
                                // identity motion; -1 elsewhere (not measured)
  int substeps = 1;             // the parts the frame was run in (Simulation::step); the
                                // timings and counts above are their sums
  nlohmann::json to_json() const;
};

// How an object's surface was sampled at frame 0.
struct ObjectSampling {
  bool refined = false;  // by Delaunay refinement, else by darts
  std::string why;       // sampling "auto" and refined: why darts would not do, else ""
};

// Frame 0: sample the scene, tetrahedralize, label from the solids, repair. An object whose
// sampling is "auto" is sampled by darts, and, where its surface then is not faithful
// (unfaithful_reason), sampled again by Delaunay refinement, the others as they were; an auto
// object whose solid's Euler characteristic is unknown (a self-intersecting mesh), whose dart
// surface could not be checked, is refined from the start. keep_triangulation keeps CGAL's
// triangulation with the mesh, for the `cgal` locator. With `sampling`, how each object was
// sampled. Throws InputError when the samples do not make a 3D mesh.
Frame initial_frame(const Scene& scene, int threads, bool keep_triangulation = false,
                    std::vector<ObjectSampling>* sampling = nullptr);

// The most threads a stage may take: the command line's limit, and Python's.
constexpr int kMaxThreads = 1024;

// Throws InputError "threads must be from 1 to 1024, got N" for a count outside that range
// (OpenMP would try to allocate a team of any size).
void check_threads(int threads);

// How a simulation steps, beyond what its scene says.
struct SimulationSettings {
  int threads = 1;                 // threads of every parallel stage; results do not depend on it
  std::string locator = "region";  // the point locator of the relabel step (make_locator)
  double grid_density = 0;         // the locator's grid density, 0 for its default
  std::string remesh;              // "local": update the previous mesh where it changed
                       // (local_delaunay_update); "rebuild": triangulate anew; empty: the
                       // scene's (Scene::remesh). The same cells either way; the `cgal`
                       // locator always rebuilds
};

// The longest step a motion may give a point in one frame and still be followed by the
// relabel: reverse advection finds a cell's old label only while its points moved less than
// about the cells around them, the air lattice's near the surface. Measured with a rigid
// translation of a sphere (h 0.05, 16 h in all): with a lattice spacing of 2, 3, 4, 6 h the
// volume kept to 0.1% up to 1.5, 3, 4, 6 h a frame and lost 4%, 16%, 2%, - beyond
// (docs/performance.md, "Steps the method can take").
constexpr double kMaxStepInLatticeSpacings = 0.75;
// The most substeps a frame of a divisible motion is split into (Simulation::step): a frame
// that would need more is refused as one of an indivisible motion is.
constexpr int kMaxSubsteps = 64;
// kMaxStepInLatticeSpacings times the scene's lattice spacing, in scene units.
double max_step(const Scene& scene);

// The frame being made from the current one, handed from stage to stage by step().
struct NextFrame {
  Frame frame;                 // the moved points; remesh() adds the cells, relabel() labels
  std::vector<Vec3> previous;  // #V where each point was in the current frame
  FrameMetrics metrics;        // what the stages measured (timings, counters)
};

// Runs the frame loop over a frame, one step at a time.
class Simulation {
 public:
  // The scene's simulation as `ddmesh run` steps it: frame 0 sampled (initial_frame), the
  // scene's motion, its resampling, and the locator built over frame 0 (so that one too large
  // for memory is refused here). The scene must outlive the simulation. Throws InputError,
  // naming `origin` (the scene file) or the locator's setting, on what cannot be run.
  // `motion`, when given, replaces the scene's (the Python bindings' motion callables).
  Simulation(const Scene& scene, const std::string& origin, const SimulationSettings& settings,
             std::unique_ptr<Motion> motion = nullptr);

  // From parts, for programs and tests with frames or motions of their own: calls
  // motion->initialize on the initial points; without a resampler the motion's points are
  // remeshed as they are. Remeshes keep CGAL's Delaunay hierarchy when `initial` has it.
  Simulation(Frame initial, std::unique_ptr<Motion> motion, std::unique_ptr<PointLocator> locator,
             int threads, std::optional<Resampler> resampler = std::nullopt);

  // Goes on from a checkpoint of the scene's simulation (the motion is not initialized again:
  // the points carry their attributes). Throws InputError, naming `origin` (the checkpoint
  // file), when the checkpoint's cells cannot be rebuilt as they were.
  static Simulation resume(const Scene& scene, const std::string& scene_origin,
                           const SimulationSettings& settings, Checkpoint c,
                           const std::string& origin);
  // The state of the current frame, for resume().
  Checkpoint checkpoint(uint64_t scene_hash, std::vector<double> totals) const;

  const Frame& frame() const { return frame_; }
  int index() const { return index_; }
  // How each object of the scene was sampled at frame 0 (empty for a simulation from parts
  // or a checkpoint).
  const std::vector<ObjectSampling>& initial_sampling() const { return sampling_; }
  // The current frame's material surfaces (extracted when it became current).
  const std::vector<MaterialSurface>& surfaces() const { return surfaces_; }
  // #V where each point of the current frame was in the previous one (frame 0: itself).
  const std::vector<Vec3>& previous_positions() const { return previous_; }

  // The stages of step(), in order. Each adds its seconds to next.metrics.timings.
  //
  // Motion: the scene's motion moves the current frame's points (the locator is first built
  // over the current frame: resampling and relabeling use it), then resampling; created
  // points get fresh ids.
  NextFrame move();
  // A scene's simulation refuses a motion that moves a point farther than max_step(scene) in
  // one frame (InputError naming the point, how far it went and the limit); the simulation
  // is then unchanged. A point may leave the scene's domain: the mesh's hull grows with it,
  // without air lattice beyond the domain.
  //
  // Motion with positions the caller computed: #V, one for each point of the current frame,
  // in its order; then resampling as move(). Throws std::invalid_argument, naming what is
  // wrong, when positions has the wrong length or a non-finite value; the simulation is then
  // unchanged.
  NextFrame move_to(std::vector<Vec3> positions);
  // Remesh: the Delaunay tetrahedralization of next's points; a point that landed exactly on
  // another is dropped (counted in merged_points). With remesh "local", the current mesh is
  // updated where it stopped being Delaunay (local_delaunay_update), else (or when that gives
  // up) rebuilt, with CGAL's parallel insertion on more than one thread: the same arrays.
  void remesh(NextFrame& next) const;
  // Relabel: each new cell's label from the current frame (relabel_cells).
  void relabel(NextFrame& next) const;
  // Repair, in a scene's simulation: the closing air gaps thinner than the mesh resolves
  // (close_thin_air) and the shards (remove_shards) that relabeling left; then the
  // non-manifold edges and pinched vertices (repair_surface).
  void repair(NextFrame& next) const;
  // Surface: next becomes the current frame; its material surfaces are extracted and measured.
  // Returns its metrics.
  FrameMetrics advance(NextFrame next);

  // Metrics of the current frame (surface statistics, vertex classes, memory).
  FrameMetrics measure() const;
  // The identity drift of the current frame: relabel it against itself, no displacement.
  double identity_drift();
  // One frame: move(), remesh, relabel, repair, advance. A frame whose motion moves a point
  // farther than max_step(scene), when the motion is divisible (Motion::divisible), is run as
  // the fewest equal substeps that move no point farther (at most kMaxSubsteps), each through
  // every stage, the last one the frame: its previous positions are those at the frame's
  // start, its metrics the sums of the substeps'.
  FrameMetrics step();
  // The same with positions the caller computed (move_to).
  FrameMetrics step(std::vector<Vec3> positions);

 private:
  struct SceneParts;
  Simulation(SceneParts parts, const Scene& scene, const SimulationSettings& settings);
  Simulation(Frame initial, std::unique_ptr<Motion> motion, std::unique_ptr<PointLocator> locator,
             int threads, std::optional<Resampler> resampler, bool initialize);
  // The scene's and the settings' choices a frame's stages read (a new simulation's and a
  // resumed one's alike): the remesh, the largest step, the repair's thresholds.
  void take_settings(const Scene& scene, const SimulationSettings& settings);
  // Builds the locator over the current frame unless it already indexes it.
  void build_locator(StepTimings& timings);
  // Throws InputError when `moved` moves a point farther than max_step_.
  void check_step(const MovedPoints& moved) const;
  // Resampling and fresh ids after a motion: the rest of the motion stage.
  NextFrame finish_motion(MovedPoints moved, StepTimings timings);
  // The motion over the part [from, to] of the frame being made, the locator first built
  // over the current frame; adds its seconds to `timings`.
  MovedPoints motion_part(double from, double to, StepTimings& timings);
  // The substeps a frame whose whole motion is `moved` needs (1 when it is within max_step_,
  // or when the motion is not divisible: check_step then refuses it).
  int substeps_for(const MovedPoints& moved) const;
  // measure()'s figures of the current frame, written into m (its stages' figures kept).
  void measure_into(FrameMetrics& m) const;
  // The frame as `parts` substeps; `timings` has the whole-frame motion's seconds. A substep
  // refused (InputError: it still moved a point too far) puts the simulation back as it was
  // before the frame, which is tried again in twice the parts, or refused past kMaxSubsteps.
  FrameMetrics run_substeps(int parts, StepTimings timings);
  // The substeps themselves.
  FrameMetrics substeps(int parts, StepTimings timings);
  FrameMetrics run_stages(NextFrame next);

  Frame frame_;
  std::unique_ptr<Motion> motion_;
  std::unique_ptr<PointLocator> locator_;
  const Frame* located_ = nullptr;  // the frame the locator was built over, if still current
  int threads_;
  bool hierarchy_;            // remesh with CGAL's Delaunay hierarchy kept (for the `cgal` locator)
  bool local_remesh_ = true;  // SimulationSettings::remesh is "local"
  std::optional<Resampler> resampler_;
  double max_step_ = INFINITY;   // max_step(scene) for a scene's simulation; none from parts
  size_t min_piece_faces_ = 0;   // the scene's resample.min_piece_faces (remove_shards); 0: off
  double close_gaps_below_ = 0;  // resample.close_gaps_below in scene units (close_thin_air)
  int index_ = 0;
  uint64_t next_id_ = 0;
  std::vector<MaterialSurface> surfaces_;
  std::vector<Vec3> previous_;
  std::vector<ObjectSampling> sampling_;
};

}  // namespace ddmesh
