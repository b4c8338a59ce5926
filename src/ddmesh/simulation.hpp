// ddmesh: the frame loop of the thesis (chapter 3): motion, remesh, relabel, surface.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ddmesh/locate/locator.hpp"
#include "ddmesh/mesh.hpp"
#include "ddmesh/motion/motion.hpp"
#include "ddmesh/resample.hpp"
#include "ddmesh/scene.hpp"
#include "ddmesh/surface.hpp"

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
  std::map<Label, MaterialStats> materials;
  double identity_drift = -1;  // frame 0: share of cells relabeled differently by the
                               // identity motion; -1 elsewhere (not measured)
  nlohmann::json to_json() const;
};

// Frame 0: sample the scene, tetrahedralize, label from the solids. keep_triangulation keeps
// CGAL's triangulation with the mesh, for the `cgal` locator.
// Throws InputError when the samples do not make a 3D mesh.
Frame initial_frame(const Scene& scene, int threads, bool keep_triangulation = false);

// Runs the frame loop over a frame, one step at a time.
class Simulation {
 public:
  // Calls motion->initialize on the initial points. Without a resampler the motion's points
  // are remeshed as they are.
  Simulation(Frame initial, std::unique_ptr<Motion> motion, std::unique_ptr<PointLocator> locator,
             int threads, std::optional<Resampler> resampler = std::nullopt);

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

struct RunOptions {
  int frames = -1;      // -1: the scene's
  std::string out_dir;  // empty: out/<scene name>
  int threads = 1;
  std::string locator = "walk";
  double grid_density = 0;  // 0: the locator's default
  bool quiet = false;
  bool ply = true, obj = false, vtu = false, png = false;  // files per frame (--format)
  int every = 1;  // write every k-th frame's files (frame 0 and the last always)
};

// The whole run: frame 0 and `frames` steps (resampled as the scene says), writing
// DIR/frames/frame_NNNNN.ply (and .vtu with DIR/series.pvd), DIR/metrics.jsonl (every frame) and
// DIR/run.json. Everything that can be checked is checked before the output folder is touched.
// Returns the output folder.
std::string run_simulation(const Scene& scene, const std::string& origin, RunOptions options);

}  // namespace ddmesh
