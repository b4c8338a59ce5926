// ddmesh: `ddmesh bench air`, the built-in scenes with uniform and with graded air side by side.
#pragma once

#include <string>
#include <vector>

namespace ddmesh {

struct AirBenchOptions {
  std::vector<std::string> scenes;  // built-in scene names; empty: all of them
  int frames = 0;                   // frames a scene; 0: the scene's
  int threads = 1;
  std::string json;  // write the results as JSON too, if not empty
};

// Runs each scene with `ddmesh run`'s pipeline (its Simulation, the scene's settings) once
// with "air": "uniform" and once with "graded", at the same spacing, and prints for each: the
// cells of frame 0 and their mean over the frames, the seconds a frame (frame 0 apart), and
// at the last frame the materials' volume as a share of frame 0's, their pieces, the most
// pieces of any frame and the largest crease 99th percentile; then graded's cells and time
// as ratios of uniform's.
int bench_air(const AirBenchOptions& options);

}  // namespace ddmesh
