// ddmesh command line: `ddmesh blender`, a run folder into Blender (scripts/blender_import.py).
#pragma once

#include <string>
#include <vector>

namespace ddmesh_cli {

struct BlenderOptions {
  std::string dir;          // the run folder
  bool render = false;      // also render every written frame with Cycles into DIR/blender/
  std::vector<int> frames;  // with render: only these frames
  int samples = 16;         // Cycles samples a pixel
  int percent = 100;        // resolution, percent of the PNG pictures' 960 by 720
};

// Writes DIR/scene.blend (and with `render` DIR/blender/frame_NNNNN.png) by running Blender in
// the background on scripts/blender_import.py, which is looked for next to the installed
// program (BIN/../share/ddmesh/) and then in the source tree it was built from. Throws
// ddmesh::InputError, before Blender starts and with nothing written, when DIR is not a run
// folder, holds no PLY frames, or Blender is not on the PATH; returns the exit code.
int blender(const BlenderOptions& options);

}  // namespace ddmesh_cli
