// ddmesh: motions, the user-defined function of the thesis that moves a frame's points.
//
// A motion is one function of the current frame that returns the next frame's points. The
// built-in ones (rigid, jitter, weathering, collision) are registered by name and chosen by
// the scene's "motion": {"type": NAME, ...}; a program using the library registers its own
// with register_motion() and then runs scenes that name it (examples/user_motion.cpp).
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/io/json_reader.hpp"
#include "ddmesh/surface/extraction.hpp"

namespace ddmesh {

struct Scene;

// Id a motion gives to a point it creates; the frame loop replaces it with a fresh id.
constexpr uint64_t kNewId = UINT64_MAX;

// What a motion sees: the labeled frame index - 1 and its material surfaces.
struct MotionInput {
  const Frame& frame;
  const std::vector<MaterialSurface>& surfaces;  // material_surfaces(frame.mesh)
  int index;                                     // the frame to make
  const std::vector<Vec3>* previous = nullptr;   // where frame's points were before it, if known
  // The part of the frame's interval to move over, from its start (0) to its end (1): a
  // divisible motion (Motion::divisible) is asked for substeps [k / n, (k + 1) / n], `frame`
  // then holding the points at `from`; any other motion sees only [0, 1].
  double from = 0, to = 1;
  int threads = 1;  // threads the motion may use (its result must not depend on them)
};

// What a motion returns: the next frame's points, each with where it was in the previous
// frame (for a created point, where it was born). All arrays have #V' entries.
struct MovedPoints {
  PointSet points;             // ids are those of the previous frame, or kNewId
  std::vector<Vec3> previous;  // #V' positions in the previous frame

  // Keeps only the points at `kept` (increasing indices), with their previous positions.
  void keep_only(const std::vector<uint32_t>& kept) {
    points.keep_only(kept);
    PointSet::KeepOnly{kept}(previous);
  }
};

class Motion {
 public:
  virtual ~Motion() = default;
  // Sets the attributes the motion carries with the points of frame 0 (e.g. durability).
  virtual void initialize(PointSet& /*points*/) {}
  // Moves the points of input.frame to those of frame input.index. It may drop points and
  // add new ones, and must keep every other attribute of a point it keeps.
  virtual MovedPoints advance(const MotionInput& input) = 0;
  // Whether advance() follows input.from and input.to exactly, so that a frame that moves a
  // point farther than the relabel can follow is run as substeps (Simulation::step). Motions
  // that cannot say where a point is partway through a frame are refused such frames.
  virtual bool divisible() const { return false; }
  // The motion's own state (a random generator's, say) as bytes, kept in every checkpoint: a
  // motion whose advance() depends on more than its input and its parameters saves that here
  // and takes it back in restore_state(), so that a resumed run gives the same frames. The
  // built-in motions keep none. restore_state throws InputError on bytes it cannot read.
  virtual std::string save_state() const { return {}; }
  virtual void restore_state(const std::string& /*state*/) {}
};

// Makes a motion from the scene and its "motion" JSON (read with `params`, which names the
// scene file and key in its errors). The scene outlives the motion.
using MotionFactory =
    std::function<std::unique_ptr<Motion>(const Scene& scene, const JsonReader& params)>;

// Registers a motion type for scenes to name; a later registration of a name replaces it.
void register_motion(const std::string& type, MotionFactory factory);

// The registered type names, sorted.
std::vector<std::string> motion_types();

// The scene's motion from its JSON ("type": one of motion_types()); throws InputError naming
// the key when the JSON is wrong. `origin` names the scene file in messages.
std::unique_ptr<Motion> make_motion(const Scene& scene, const std::string& origin);

// A point kept by a motion: the input point v with every attribute, at `position`.
inline void keep_point(MovedPoints& out, const PointSet& in, size_t v, Vec3 position) {
  out.points.push_back_from(in, v, position);
  out.previous.push_back(in.positions[v]);
}

}  // namespace ddmesh
