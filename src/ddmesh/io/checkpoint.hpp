// ddmesh: checkpoints of a run, so that a killed run can be resumed and give the same frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

// Everything the frame loop needs to go on from a frame: its points with all their
// attributes, where they were in the frame before, its cell labels, the air lattice of frame
// 0 (the resampler's memory) and the run's time totals. The cells are not stored: they are
// rebuilt by triangulating the points (CGAL gives the same cells in the same order for the
// same points), and cells_hash, a hash of the cells when the checkpoint was written, proves it.
// The motion's own state is kept as the bytes Motion::save_state() gave (the built-in
// motions keep none: their randomness hashes frame and id).
struct Checkpoint {
  uint64_t scene_hash = 0;  // scene_fingerprint of the scene the run was started with
  int32_t frame = 0;
  uint64_t next_id = 0;
  PointSet points;
  std::vector<Vec3> previous;
  std::vector<Label> labels;
  uint64_t cells_hash = 0;
  std::vector<Vec3> lattice_home;
  std::vector<double> totals;  // the run's seconds per step so far, then its wall seconds
  std::string motion_state;    // Motion::save_state()
};

// A fingerprint of a scene's JSON: a checkpoint only resumes the scene it was written for.
uint64_t scene_fingerprint(const std::string& scene_json);

// A hash of a mesh's cells (vertex indices, in order).
uint64_t cells_hash(const TetMesh& mesh);

// The checkpoint as bytes: "DDMESHCK", a format version, the fields, and a checksum of all
// that comes before it.
std::string encode_checkpoint(const Checkpoint& c);

// Reads encoded bytes back. Throws InputError naming `origin` when they are not a ddmesh
// checkpoint, are of another version, are truncated or fail the checksum.
Checkpoint decode_checkpoint(const std::string& bytes, const std::string& origin);

}  // namespace ddmesh
