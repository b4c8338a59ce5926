// ddmesh: a whole run of a scene into an output folder (what `ddmesh run` does).
#pragma once

#include <functional>
#include <set>
#include <string>

#include "ddmesh/run/frame_writers.hpp"
#include "ddmesh/scene.hpp"
#include "ddmesh/simulation.hpp"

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
