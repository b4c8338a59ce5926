// ddmesh: the frame loop of the thesis (chapter 3): motion, remesh, relabel, surface.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ddmesh/checkpoint.hpp"
#include "ddmesh/io/ply.hpp"
#include "ddmesh/locate/locator.hpp"
#include "ddmesh/mesh.hpp"
#include "ddmesh/motion/motion.hpp"
#include "ddmesh/resample.hpp"
#include "ddmesh/scene.hpp"
#include "ddmesh/surface/extraction.hpp"
#include "ddmesh/surface/statistics.hpp"

namespace ddmesh {

struct StepTimings {
  double motion = 0, remesh = 0, locator_build = 0, relabel = 0, repair = 0, surface = 0,
         output = 0;
  double total() const {
    return motion + remesh + locator_build + relabel + repair + surface + output;
  }
};

// What one frame measured; one line of metrics.jsonl.
struct FrameMetrics {
  int frame = 0;
  size_t vertices = 0, cells = 0;
  StepTimings timings;
  uint64_t queries = 0, inside_tests = 0, walk_steps = 0, outside_queries = 0;
  size_t merged_points = 0;  // points the motion put onto another point, dropped
  ResampleStats resample;
  size_t repaired_cells = 0;  // cells relabeled by repair_nonmanifold_edges
  size_t border_vertices = 0, floaters = 0, shared = 0;
  size_t resident_bytes = 0;  // the process's resident memory after the frame (0: unknown)
  std::map<Label, MaterialStats> materials;
  double identity_drift = -1;  // frame 0: share of cells relabeled differently by the
                               // identity motion; -1 elsewhere (not measured)
  nlohmann::json to_json() const;
};

// Frame 0: sample the scene, tetrahedralize, label from the solids, repair. keep_triangulation
// keeps CGAL's triangulation with the mesh, for the `cgal` locator.
// Throws InputError when the samples do not make a 3D mesh.
Frame initial_frame(const Scene& scene, int threads, bool keep_triangulation = false);

// The samples of object `object` that are not on its material's labeled surface, when that
// surface is not faithful (not closed, or not the object's Euler characteristic) and the
// object is its material's only one, leaving out samples with the solid on all sides (on a
// face of a self-intersecting mesh inside another part of it): where a part too thin for the
// spacing broke. Empty otherwise.
std::vector<Vec3> unfaithful_samples(const Scene& scene, const Frame& frame,
                                     const std::vector<MaterialSurface>& surfaces,
                                     const std::map<Label, MaterialStats>& stats, size_t object);

// Runs the frame loop over a frame, one step at a time.
class Simulation {
 public:
  // Calls motion->initialize on the initial points. Without a resampler the motion's points
  // are remeshed as they are.
  Simulation(Frame initial, std::unique_ptr<Motion> motion, std::unique_ptr<PointLocator> locator,
             int threads, std::optional<Resampler> resampler = std::nullopt);

  // Goes on from a checkpoint (the motion is not initialized again: the points carry their
  // attributes). Throws InputError, naming `origin`, when the checkpoint's cells cannot be
  // rebuilt as they were.
  static Simulation resume(Checkpoint c, std::unique_ptr<Motion> motion,
                           std::unique_ptr<PointLocator> locator, int threads,
                           std::optional<Resampler> resampler, const std::string& origin);
  // The state of the current frame, for resume().
  Checkpoint checkpoint(uint64_t scene_hash, std::vector<double> totals) const;

  const Frame& frame() const { return frame_; }
  int index() const { return index_; }
  const std::vector<MaterialSurface>& surfaces() const { return surfaces_; }
  // #V where each point of the current frame was in the previous one (frame 0: itself).
  const std::vector<Vec3>& previous_positions() const { return previous_; }

  // Metrics of the current frame (surface and stats), timing the surface step.
  FrameMetrics measure();
  // The identity drift of the current frame: relabel it against itself, no displacement.
  double identity_drift();
  // Moves to the next frame: motion, resampling, remesh, relabel, then measure().
  FrameMetrics step();

 private:
  Simulation(Frame initial, std::unique_ptr<Motion> motion, std::unique_ptr<PointLocator> locator,
             int threads, std::optional<Resampler> resampler, bool initialize);

  Frame frame_;
  std::unique_ptr<Motion> motion_;
  std::unique_ptr<PointLocator> locator_;
  int threads_;
  std::optional<Resampler> resampler_;
  int index_ = 0;
  uint64_t next_id_ = 0;
  std::vector<MaterialSurface> surfaces_;
  std::vector<Vec3> previous_;
};

// A cut-away view of a frame: the material cells whose centroid lies behind the plane
// through `origin` with normal `toward_eye`, as the faces that bound them, one triangle each
// (its own three vertices). cut[f] is 1 for a face on the cut (towards a material cell in
// front of the plane), 0 for a face of the surface; render() outlines the cut faces, so the
// tetrahedra show.
struct Cutaway {
  ColoredTriangleMesh mesh;
  std::vector<uint8_t> cut;
};
Cutaway cutaway_mesh(const Scene& scene, const Frame& frame, Vec3 origin, Vec3 toward_eye);

// How a run ended: its output folder, and the exit code (0, or 130 / 143 when SIGINT /
// SIGTERM stopped it after finishing a frame and writing a checkpoint).
struct RunResult {
  std::string dir;
  int exit_code = 0;
};

struct RunOptions {
  int frames = -1;      // -1: the scene's
  std::string out_dir;  // empty: out/<scene name>
  int threads = 1;
  std::string locator = "region";
  double grid_density = 0;  // 0: the locator's default
  bool quiet = false;
  bool ply = true, obj = false, vtu = false, png = false;  // files per frame (--format)
  bool cutaway = false;  // PNG pictures cut open (cutaway_mesh) by a vertical plane facing the eye
  int every = 1;         // write every k-th frame's files (frame 0 and the last always)
  int checkpoint_every = -1;  // frames between checkpoints, 0 for none; -1: the scene's
  bool force = false;         // overwrite a folder that holds a previous run
  bool resume = false;        // go on from the folder's checkpoint
};

// The whole run: frame 0 and `frames` steps (resampled as the scene says), writing
// DIR/frames/frame_NNNNN.ply (and .vtu with DIR/series.pvd), DIR/metrics.jsonl (every frame),
// DIR/run.json and, every checkpoint_every frames, DIR/checkpoint.ddmc. Everything that can
// be checked is checked before the output folder is touched. A folder holding a previous run
// is refused unless `force` (overwrite) or `resume` (go on from its checkpoint: the frames
// come out byte for byte as an uninterrupted run's). SIGINT and SIGTERM end the run after
// the current frame, with a checkpoint.
RunResult run_simulation(const Scene& scene, const std::string& origin, RunOptions options);

}  // namespace ddmesh
