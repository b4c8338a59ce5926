// ddmesh: a hash grid of points answering "is any of them closer than r to p?".
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "ddmesh/random.hpp"
#include "ddmesh/vec3.hpp"

namespace ddmesh {

// Cells of size r, so that a query looks at the 27 cells around it. Flat arrays: an
// open-addressing table of the occupied cells (linear probing), each holding the head of a
// list of its points threaded through `next_`.
class DiskGrid {
 public:
  explicit DiskGrid(double r) : r_(r) {}

  bool free(Vec3 p) const {
    if (points_.empty()) return true;
    const Coord c = cell(p);
    for (int64_t a = c[0] - 1; a <= c[0] + 1; ++a)
      for (int64_t b = c[1] - 1; b <= c[1] + 1; ++b)
        for (int64_t d = c[2] - 1; d <= c[2] + 1; ++d)
          for (int32_t q = head_[find({a, b, d})]; q >= 0; q = next_[q])
            if (dot(p - points_[q], p - points_[q]) < r_ * r_) return false;
    return true;
  }
  void insert(Vec3 p) {
    if (2 * (cells_ + 1) > keys_.size()) grow();
    const Coord c = cell(p);
    const size_t s = find(c);
    if (head_[s] < 0) keys_[s] = c, ++cells_;
    next_.push_back(head_[s]);
    head_[s] = int32_t(points_.size());
    points_.push_back(p);
  }

 private:
  using Coord = std::array<int64_t, 3>;

  Coord cell(Vec3 p) const {
    return {int64_t(std::floor(p.x / r_)), int64_t(std::floor(p.y / r_)),
            int64_t(std::floor(p.z / r_))};
  }
  static uint64_t hash(const Coord& c) {
    return mix64(uint64_t(c[0]) * 73856093u ^ uint64_t(c[1]) * 19349663u ^
                 uint64_t(c[2]) * 83492791u);
  }
  // The slot of cell c: where it is, or the empty slot where it would go.
  size_t find(const Coord& c) const {
    const size_t mask = keys_.size() - 1;
    size_t s = hash(c) & mask;
    while (head_[s] >= 0 && keys_[s] != c) s = (s + 1) & mask;
    return s;
  }
  void grow() {
    std::vector<Coord> keys = std::move(keys_);
    std::vector<int32_t> heads = std::move(head_);
    keys_.assign(keys.empty() ? 64 : 2 * keys.size(), Coord{});
    head_.assign(keys_.size(), -1);
    for (size_t s = 0; s < keys.size(); ++s)
      if (heads[s] >= 0) {
        const size_t t = find(keys[s]);
        keys_[t] = keys[s];
        head_[t] = heads[s];
      }
  }

  double r_;
  std::vector<Coord> keys_;    // the cell of each slot
  std::vector<int32_t> head_;  // the last point inserted in the slot's cell, -1: empty slot
  size_t cells_ = 0;           // occupied slots
  std::vector<Vec3> points_;
  std::vector<int32_t> next_;  // the point inserted before it in its cell, -1 for none
};

}  // namespace ddmesh
