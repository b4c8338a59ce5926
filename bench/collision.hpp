// ddmesh: `ddmesh bench collision`, a collision scene's surfaces against the exact shape its
// motion gives (CollisionShape): how much of its roughness is the motion's own sharp edges.
#pragma once

#include <string>

namespace ddmesh {

struct CollisionBenchOptions {
  std::string scene = "demo";  // a built-in name or a scene file: two objects, a collision
  int every = 10;              // measure every this many frames (and the last)
  int frames = 0;              // 0: the scene's
  int threads = 1;
  std::string json;      // write the results here too, if not empty
  std::string pictures;  // a folder for SCENE_collision.png: the surfaces of 8 measured frames
};

// Runs the scene with `ddmesh run`'s pipeline at its settings and prints, every `every`
// frames: ddmesh's volume and the exact shape's, the distance of the surface from the exact
// shape (rms and max, in units of h), the pieces and the fewest faces of one, the crease 99th
// percentile over every edge and over the edges more than 2 h from the exact shape's sharp
// edges, and the share of edges within 2 h of them.
int bench_collision(const CollisionBenchOptions& options);

}  // namespace ddmesh
