// A user-written motion with the ddmesh library: a twist about the z axis that grows with
// height, by a random amount each frame, registered as "twist" and run on a scene that
// names it.
//
//   build/examples/user_motion OUT_DIR [FRAMES] [--resume]
//
// A motion is one function of the frame (points, mesh, labels, surfaces) that returns the
// next frame's points, each with where it was before. Keep every point's id and attributes
// (keep_point does), give created points kNewId, and ddmesh remeshes, relabels and writes
// the frames. A motion with state of its own (here its random generator) saves it in
// save_state() and takes it back in restore_state(), so that --resume gives the same frames.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

#include "ddmesh/core/error.hpp"
#include "ddmesh/motion/motion.hpp"
#include "ddmesh/run/run.hpp"
#include "ddmesh/scene/scene.hpp"

namespace {

class Twist final : public ddmesh::Motion {
 public:
  Twist(double degrees_per_unit, uint64_t seed)
      : rate_(degrees_per_unit * M_PI / 180), random_(seed) {}

  ddmesh::MovedPoints advance(const ddmesh::MotionInput& input) override {
    const ddmesh::PointSet& in = input.frame.points;
    const double rate = rate_ * std::uniform_real_distribution<double>(0.5, 1.5)(random_);
    ddmesh::MovedPoints out;
    for (size_t v = 0; v < in.size(); ++v) {
      ddmesh::Vec3 p = in.positions[v];
      if (in.object[v] >= 0) {  // object points turn; the air lattice stays
        const double a = rate * p.z, c = std::cos(a), s = std::sin(a);
        p = {c * p.x - s * p.y, s * p.x + c * p.y, p.z};
      }
      ddmesh::keep_point(out, in, v, p);
    }
    return out;
  }

  std::string save_state() const override {
    std::ostringstream out;
    out << random_;
    return out.str();
  }
  void restore_state(const std::string& state) override {
    std::istringstream in(state);
    if (!(in >> random_)) throw ddmesh::InputError("twist: not a random generator's state");
  }

 private:
  double rate_;             // mean radians a frame per unit of height
  std::mt19937_64 random_;  // this frame's rate: rate_ times a number in [0.5, 1.5)
};

const char* kScene = R"({
  "name": "twisted_bar", "spacing": 0.06, "domain_margin": 0.4, "frames": 20,
  "objects": [{"shape": "box", "size": [0.5, 0.5, 1.6], "material": 1}],
  "motion": {"type": "twist", "degrees_per_unit": 3}
})";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [FRAMES] [--resume]\n", argv[0]);
    return 2;
  }
  ddmesh::register_motion("twist", [](const ddmesh::Scene& scene, const ddmesh::JsonReader& r) {
    r.only_keys({"type", "degrees_per_unit"});
    return std::make_unique<Twist>(r.number("degrees_per_unit", 2.0), scene.seed);
  });
  try {
    const ddmesh::Scene scene =
        ddmesh::parse_scene(nlohmann::json::parse(kScene), "user_motion scene");
    ddmesh::RunOptions options;
    options.out_dir = argv[1];
    options.frames = argc > 2 ? std::stoi(argv[2]) : -1;
    options.simulation.threads = 2;
    options.checkpoint_every = 1;
    options.resume = argc > 3 && std::strcmp(argv[3], "--resume") == 0;
    options.force = !options.resume;
    std::printf("wrote %s\n", ddmesh::run_simulation(scene, "user_motion", options).dir.c_str());
  } catch (const ddmesh::InputError& e) {
    std::fprintf(stderr, "user_motion: %s\n", e.what());
    return 2;
  }
  return 0;
}
