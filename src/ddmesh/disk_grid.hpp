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

  // The 27 cells around p's, its own first, then those sharing a face, an edge, a corner:
  // a point that is not free mostly has its near point in its own cell or beside it, and
  // the search stops there (dart throwing asks mostly for points that are not).
  bool free(Vec3 p) const {
    if (points_.empty()) return true;
    const Coord c = cell(p);
    for (const auto& o : kNearestFirst)
      for (int32_t q = slots_[find({c[0] + o[0], c[1] + o[1], c[2] + o[2]})].head; q >= 0;
           q = next_[q])
        if (dot(p - points_[q], p - points_[q]) < r_ * r_) return false;
    return true;
  }
  void insert(Vec3 p) {
    if (2 * (cells_ + 1) > slots_.size()) grow();
    const Coord c = cell(p);
    Slot& s = slots_[find(c)];
    if (s.head < 0) s.key = c, ++cells_;
    next_.push_back(s.head);
    s.head = int32_t(points_.size());
    points_.push_back(p);
  }

 private:
  using Coord = std::array<int64_t, 3>;
  struct Slot {  // a cell and the head of its list, together: one cache line a probe
    Coord key{};
    int32_t head = -1;  // the last point inserted in the cell, -1: an empty slot
  };
  static constexpr std::array<std::array<int8_t, 3>, 27> kNearestFirst = [] {
    std::array<std::array<int8_t, 3>, 27> out{};
    size_t n = 0;
    for (int ring = 0; ring <= 3; ++ring)  // the number of nonzero offsets
      for (int8_t a = -1; a <= 1; ++a)
        for (int8_t b = -1; b <= 1; ++b)
          for (int8_t d = -1; d <= 1; ++d)
            if ((a != 0) + (b != 0) + (d != 0) == ring) out[n++] = {a, b, d};
    return out;
  }();

  Coord cell(Vec3 p) const {
    return {int64_t(std::floor(p.x / r_)), int64_t(std::floor(p.y / r_)),
            int64_t(std::floor(p.z / r_))};
  }
  static uint64_t hash(const Coord& c) {
    return mix64(uint64_t(c[0]) * 73856093u ^ uint64_t(c[1]) * 19349663u ^
                 uint64_t(c[2]) * 83492791u);
  }
  static bool same(const Coord& a, const Coord& b) {  // not std::array's ==, a memcmp call
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
  }
  // The slot of cell c: where it is, or the empty slot where it would go.
  size_t find(const Coord& c) const {
    const size_t mask = slots_.size() - 1;
    size_t s = hash(c) & mask;
    while (slots_[s].head >= 0 && !same(slots_[s].key, c)) s = (s + 1) & mask;
    return s;
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : 2 * old.size(), Slot{});
    for (const Slot& s : old)
      if (s.head >= 0) slots_[find(s.key)] = s;
  }

  double r_;
  std::vector<Slot> slots_;
  size_t cells_ = 0;  // occupied slots
  std::vector<Vec3> points_;
  std::vector<int32_t> next_;  // the point inserted before it in its cell, -1 for none
};

}  // namespace ddmesh
