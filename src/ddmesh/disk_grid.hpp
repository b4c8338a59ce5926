// ddmesh: a hash grid of points answering "is any of them closer than r to p?".
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "ddmesh/random.hpp"
#include "ddmesh/vec3.hpp"

namespace ddmesh {

// Cells of size r, so that a query looks at the 27 cells around it.
class DiskGrid {
 public:
  explicit DiskGrid(double r) : r_(r) {}

  bool free(Vec3 p) const {
    const auto [i, j, k] = cell(p);
    for (int64_t a = i - 1; a <= i + 1; ++a)
      for (int64_t b = j - 1; b <= j + 1; ++b)
        for (int64_t c = k - 1; c <= k + 1; ++c) {
          const auto it = cells_.find(key(a, b, c));
          if (it == cells_.end()) continue;
          for (const Vec3& q : it->second)
            if (dot(p - q, p - q) < r_ * r_) return false;
        }
    return true;
  }
  void insert(Vec3 p) {
    const auto [i, j, k] = cell(p);
    cells_[key(i, j, k)].push_back(p);
  }

 private:
  std::array<int64_t, 3> cell(Vec3 p) const {
    return {int64_t(std::floor(p.x / r_)), int64_t(std::floor(p.y / r_)),
            int64_t(std::floor(p.z / r_))};
  }
  static uint64_t key(int64_t i, int64_t j, int64_t k) {
    return mix64(uint64_t(i) * 73856093u ^ uint64_t(j) * 19349663u ^ uint64_t(k) * 83492791u);
  }

  double r_;
  std::unordered_map<uint64_t, std::vector<Vec3>> cells_;
};

}  // namespace ddmesh
