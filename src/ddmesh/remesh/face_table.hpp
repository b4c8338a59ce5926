// ddmesh: the faces of a tetrahedral mesh by their vertices, for the local update's
// triangulation of the cavity (remesh/local_update.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "ddmesh/core/hash_table.hpp"
#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

using Triple = std::array<uint32_t, 3>;

// The face of a cell opposite its corner i: its vertices (mapped by `to`) sorted, and whether
// (sorted face, corner i) is an odd permutation of the cell. Two cells sharing a face see it
// with opposite parities; a cell on the same side of it as another, with the same parity.
struct OrientedFace {
  Triple v;
  bool odd;
};

template <typename Map>
OrientedFace face_of(const std::array<uint32_t, 4>& cell, int i, Map to) {
  Triple f;
  for (int j = 0, k = 0; j < 4; ++j)
    if (j != i) f[k++] = to(cell[j]);
  bool odd = (3 - i) % 2 == 1;  // moving corner i last passes the 3 - i corners after it
  for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {0, 1}})
    if (f[a] > f[b]) {
      std::swap(f[a], f[b]);
      odd = !odd;
    }
  return {f, odd};
}

// The faces of a mesh by their sorted vertices (open addressing): one side of each, as
// 4 * cell + corner; the other side is the cell's neighbor there. After the mesh changed in
// some slots (GrowingDelaunay::update), `update` adds their cells' faces, each over the entry
// of the same face; a face whose cells all died keeps a stale entry, which `find` recognizes
// (the cell in that slot now lacks the face). A face that lives on has a new cell on the side
// where one died, so its entry is renewed.
class FaceTable {
 public:
  void build(const TetMesh& mesh) {
    mesh_ = &mesh;
    size_t capacity = 16;
    while (capacity < 5 * mesh.size()) capacity *= 2;  // about 2 faces a cell: load under 0.4
    mask_ = capacity - 1;
    entries_ = 0;
    keys_.resize(capacity);
    sides_.assign(capacity, -1);
    for (size_t c = 0; c < mesh.size(); ++c)
      for (int j = 0; j < 4; ++j) {
        const int32_t n = mesh.neighbors[c][j];
        if (n >= 0 && size_t(n) < c) continue;  // the face is there from n already
        const Triple f = face_of(mesh.cells[c], j, [](uint32_t v) { return v; }).v;
        const size_t slot = slot_of(f);  // empty: each face is added once
        keys_[slot] = f;
        sides_[slot] = int32_t(4 * c + j);
        ++entries_;
      }
  }
  void update(const std::vector<int32_t>& cells) {
    // build leaves the load at most 0.5 (hull faces are entries of their own): up to 0.7 here
    if (10 * (entries_ + 4 * cells.size()) > 7 * keys_.size()) return build(*mesh_);
    for (int32_t c : cells)
      for (int j = 0; j < 4; ++j) {
        const Triple f = face_of(mesh_->cells[c], j, [](uint32_t v) { return v; }).v;
        const size_t slot = slot_of(f);
        entries_ += sides_[slot] < 0;
        keys_[slot] = f;
        sides_[slot] = 4 * c + j;
      }
  }
  // One side of face f, or -1 when no cell has it.
  int32_t find(const Triple& f) const {
    const size_t slot = slot_of(f);
    if (sides_[slot] < 0) return -1;
    const int32_t c = sides_[slot] / 4;
    const bool live =
        size_t(c) < mesh_->size() &&
        face_of(mesh_->cells[c], sides_[slot] % 4, [](uint32_t v) { return v; }).v == f;
    return live ? sides_[slot] : -1;
  }

 private:
  // Face f's slot, or the empty slot where it would go.
  size_t slot_of(const Triple& f) const {
    return probe(
        table_hash(f[0], f[1], f[2]), mask_, [this](size_t s) { return sides_[s] < 0; },
        [this, &f](size_t s) { return keys_[s] == f; });
  }

  const TetMesh* mesh_ = nullptr;
  std::vector<Triple> keys_;
  std::vector<int32_t> sides_;
  size_t mask_ = 0, entries_ = 0;
};

}  // namespace ddmesh
