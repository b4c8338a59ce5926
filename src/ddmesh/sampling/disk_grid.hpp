// ddmesh: a hash grid of points answering "is any of them closer than r to p?".
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "ddmesh/core/hash_table.hpp"
#include "ddmesh/core/vec3.hpp"

namespace ddmesh {

// Cells of size 2r, so that a query looks at the cells that [p - r, p + r] overlaps on each
// axis: two of them (its own and the nearer neighbor), three when p is within rounding of a
// cell's middle, so 8 cells, not the 27 that cells of size r would need. Flat arrays: an
// open-addressing table of the occupied cells (linear probing), each holding the head of a
// list of its points threaded through `next_`.
class DiskGrid {
 public:
  explicit DiskGrid(double r) : r_(r), size_(2 * r) {}

  // Its own cell first, then the others: a point that is not free mostly has its near point
  // in its own cell, and the search stops there (dart throwing asks mostly for points that
  // are not).
  bool free(Vec3 p) const { return free_but(p, -1); }
  // Whether none of the points but the self-th inserted is closer than r to p.
  bool free_but(Vec3 p, int32_t self) const {
    if (points_.empty()) return true;
    const Coord c = cell(p);
    Coord lo = c, hi = c;  // the cells within r of p on each axis
    for (int a = 0; a < 3; ++a) {
      // p's place in its cell, in units of the cell: the interval reaches the lower
      // neighbor below the middle, the upper one above it, and both within a margin of
      // rounding (a point's own cell is floor(x / size_) too).
      const double t = p[a] / size_, f = t - double(c[a]), margin = 1e-7 + 1e-15 * std::fabs(t);
      if (f < 0.5 + margin) lo[a] = c[a] - 1;
      if (f > 0.5 - margin) hi[a] = c[a] + 1;
    }
    if (near_in(c, p, self)) return false;
    for (int64_t x = lo[0]; x <= hi[0]; ++x)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t z = lo[2]; z <= hi[2]; ++z)
          if ((x != c[0] || y != c[1] || z != c[2]) && near_in({x, y, z}, p, self)) return false;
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

  // Whether a point of cell c other than the self-th is closer than r to p.
  bool near_in(const Coord& c, Vec3 p, int32_t self) const {
    for (int32_t q = slots_[find(c)].head; q >= 0; q = next_[q])
      if (q != self && dot(p - points_[q], p - points_[q]) < r_ * r_) return true;
    return false;
  }
  Coord cell(Vec3 p) const {
    return {int64_t(std::floor(p.x / size_)), int64_t(std::floor(p.y / size_)),
            int64_t(std::floor(p.z / size_))};
  }
  static uint64_t hash(const Coord& c) {
    return table_hash(uint64_t(c[0]), uint64_t(c[1]), uint64_t(c[2]));
  }
  static bool same(const Coord& a, const Coord& b) {  // not std::array's ==, a memcmp call
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
  }
  // The slot of cell c: where it is, or the empty slot where it would go.
  size_t find(const Coord& c) const {
    return probe(
        hash(c), slots_.size() - 1, [&](size_t s) { return slots_[s].head < 0; },
        [&](size_t s) { return same(slots_[s].key, c); });
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.empty() ? 64 : 2 * old.size(), Slot{});
    for (const Slot& s : old)
      if (s.head >= 0) slots_[find(s.key)] = s;
  }

  double r_, size_;  // the distance, and the cells' size: 2r
  std::vector<Slot> slots_;
  size_t cells_ = 0;  // occupied slots
  std::vector<Vec3> points_;
  std::vector<int32_t> next_;  // the point inserted before it in its cell, -1 for none
};

}  // namespace ddmesh
