// ddmesh: a whole run of a scene into an output folder (what `ddmesh run` does).
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <string>

#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/run/frame_writers.hpp"
#include "ddmesh/scene/scene.hpp"

namespace ddmesh {

struct RunOptions {
  int frames = -1;      // -1: the scene's
  std::string out_dir;  // empty: out/<scene name>
  SimulationSettings simulation;
  FrameFormats formats;
  int every = 1;              // write every k-th frame's files (frame 0 and the last always)
  int checkpoint_every = -1;  // frames between checkpoints, 0 for none; -1: the scene's
  bool force = false;         // overwrite a folder that holds a previous run
  bool resume = false;        // go on from the folder's checkpoint
  // With resume, a setting above is the resumed run's own (from its run.json) unless it is
  // given: set to other than its default here, or named in `given` by its run.json name
  // (frames, threads, locator, grid_density, remesh, formats, every, checkpoint_every,
  // cutaway; the command line names those typed). One given that differs from the run's is
  // refused, but frames (which extends a run) and threads (the frames do not depend on them).
  std::set<std::string> given;
};

struct RunHooks;

// A run folder being written as `ddmesh run` writes it: run.json, metrics.jsonl (a line a
// frame), the frames' files (every `every`-th and the last) and checkpoints. run_simulation
// drives one; the Python module drives one over a simulation it steps itself.
class RunFolder {
 public:
  // A new run (its own Simulation) into options.out_dir, or with options.resume (options as
  // resumed_options made them) the folder's run taken up from its checkpoint. Refuses a
  // folder that holds a previous run unless options.force; writes run.json.
  RunFolder(const Scene& scene, const std::string& origin, const RunOptions& options);
  // A new run of `sim` (of `scene`, at any frame; it outlives this) into options.out_dir.
  // With `not_resumable` (why not: a motion that is a Python function, not the scene's, cannot
  // be made again from the folder), run.json says so and a resume is refused with that.
  RunFolder(const Scene& scene, const std::string& origin, const RunOptions& options,
            Simulation& sim, const std::string& not_resumable);

  Simulation& simulation() { return *sim_; }
  int last_frame() const { return frames_; }
  bool resumed() const { return resumed_; }
  const std::filesystem::path& dir() const { return dir_; }

  // The frame the run starts from (frame 0 of a new run): its files, metrics (with the
  // sampling and warnings in run.json) and a checkpoint.
  void first_frame(const RunHooks& hooks);
  // A frame after a step of the simulation, with that step's metrics.
  void add_frame(FrameMetrics m, const RunHooks& hooks);
  // Stopped between frames: a checkpoint of the current frame, status "interrupted".
  void interrupted();
  // The simulation refused a step: status "failed" with `why`.
  void failed(const std::string& why);
  // The last frame: a checkpoint (so that the run can be extended), status "complete", totals.
  void complete();

 private:
  void start(const std::string& origin, const std::string& not_resumable);
  void resume(const std::string& origin);
  void record(FrameMetrics m, const RunHooks& hooks);
  void write_checkpoint();
  void save_run_json();
  double seconds() const;

  const Scene& scene_;
  const RunOptions o_;
  const int frames_, checkpoint_every_;
  const std::filesystem::path dir_;
  const uint64_t fingerprint_;
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  double seconds_before_ = 0;      // the run's wall seconds before the checkpoint it resumed from
  std::optional<Simulation> own_;  // the simulation, when the folder made it
  Simulation* sim_ = nullptr;
  bool resumed_ = false;
  std::optional<FrameWriters> writers_;
  nlohmann::json run_;
  StepTimings sum_;
  int checkpointed_ = -1;  // the frame of the last checkpoint this process wrote
};

// What the program around a run is told, and asked, between frames.
struct RunHooks {
  // After each frame's files and metrics are written; `frames` is the run's last frame.
  std::function<void(const FrameMetrics& m, int frames)> frame_done;
  // Asked after each frame: nonzero (a signal number, say) stops the run there, with a
  // checkpoint, run.json marked "interrupted", and this value in RunResult::stopped_by.
  std::function<int()> stop_requested;
};

// How a run ended: its output folder, what stopped it before its last frame (0: none), and
// the options it ran with (a resumed run's own).
struct RunResult {
  std::string dir;
  int stopped_by = 0;
  RunOptions options;
};

// The whole run: frame 0 and `frames` steps of the scene's Simulation, writing
// DIR/frames/frame_NNNNN.ply (and .obj, .vtu with DIR/series.pvd, png/*.png), DIR/metrics.jsonl
// (every frame), DIR/run.json and, every checkpoint_every frames, DIR/checkpoint.ddmc.
// Everything that can be checked is checked before the output folder is touched. A folder
// holding a previous run is refused unless `force` (overwrite) or `resume` (go on from its
// checkpoint, with its settings: the frames come out byte for byte as an uninterrupted
// run's; a run that reached its last frame is extended by more frames). Frame-0 surfaces
// that are not faithful are warned about on stderr and in run.json. Throws InputError on bad
// options, scenes, folders and checkpoints, naming them.
RunResult run_simulation(const Scene& scene, const std::string& origin, RunOptions options,
                         const RunHooks& hooks = {});

}  // namespace ddmesh
