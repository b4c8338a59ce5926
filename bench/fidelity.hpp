// ddmesh: `ddmesh bench enright` and `ddmesh bench zalesak`, the standard tests of surface
// trackers, ddmesh against OpenVDB's level-set advection in one process.
#pragma once

#include <string>
#include <vector>

namespace ddmesh {

struct FidelityOptions {
  std::string test = "enright";    // "enright" or "zalesak": the built-in scene of that name
  std::string scene;               // another scene file to run instead (a tuned setting, say)
  double h = 0;                    // spacing and voxel size; 0: the scene's
  int frames = 0;                  // 0: the scene's (one period)
  std::vector<int> threads{1, 2};  // thread counts to measure
  std::vector<std::string> air;    // ddmesh once with each ("uniform", "graded"); empty: the
                                   // scene's
  bool openvdb = true;             // also run OpenVDB (when built with it)
  std::string json;                // write the results here too, if not empty
  std::string pictures;            // a folder for TEST.png: the surfaces at T/2 and T
};

// Runs the test's scene with `ddmesh run`'s pipeline (its Simulation at the scene's settings)
// and with OpenVDB at the same h and frames, on each thread count, and prints for each:
// volume at T/2 and T (a share of the exact shape's), the distance of the surface at T from
// the initial shape (rms and max, in units of h), its pieces (and the share of the faces off
// the main piece at T/2), the crease 99th percentile at T, and the seconds.
int bench_fidelity(const FidelityOptions& options);

}  // namespace ddmesh
