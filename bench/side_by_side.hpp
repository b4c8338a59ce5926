// ddmesh: the side-by-side benchmarks behind `ddmesh bench relabel` and `ddmesh bench frame`.
#pragma once

#include <string>
#include <vector>

namespace ddmesh {

struct BenchOptions {
  std::string scene = "torus";        // scene file or built-in name
  double cells = 300000;              // target cell count; the spacing is scaled to reach it
  std::vector<int> threads{1, 2};     // thread counts to measure
  int repeat = 3;                     // runs per measurement; the median is reported
  std::string json;                   // write the results here too, if not empty
  std::vector<std::string> locators;  // empty: every locator (brute only on small meshes)
  int frames = 3;                     // bench frame, bench remesh: frames to run
  int warmup = 2;                     // bench relabel: frames run before the measured one
  double grid_density = 0;            // the grids' rho; 0: each grid's default
  std::string air;                    // "uniform" (the thesis' lattice) or "graded"; empty: the
                                      // scene's
};

// Relabels the same new frame with every locator, R times each, and reports build, query
// and total times, work counters, memory, speedups against `cgal` and label differences.
int bench_relabel(const BenchOptions& options);

// Runs whole frames with the Tychonievich & Jones pipeline (`cgal`) and with the other
// locators, and reports the median time of each step and the relabel step's share.
int bench_frame(const BenchOptions& options);

// Over consecutive frames of the scene's simulation, triangulates each frame's points with a
// serial rebuild, CGAL's parallel insertion, and the local update of the previous frame, and
// reports the times, the cells kept, and whether the local update's arrays are the rebuild's.
int bench_remesh(const BenchOptions& options);

// Runs frame 0 and `frames` frames stage by stage (as Simulation::step does), and reports for
// each stage the resident memory before it and its high-water mark during it (Linux), per
// cell of the frame; then the bytes of each array the last frame holds. Uses the last of
// `threads`.
int bench_memory(const BenchOptions& options);

}  // namespace ddmesh
