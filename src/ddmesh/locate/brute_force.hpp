// ddmesh: the brute-force locator, the oracle of the tests: every cell is a candidate.
#pragma once

#include <array>

#include "ddmesh/locate/locator.hpp"

namespace ddmesh {

class BruteForceLocator final : public PointLocator {
 public:
  void build(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads) override;
  int32_t locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const override;
  size_t memory_bytes() const override { return boxes_.capacity() * sizeof(boxes_[0]); }

 private:
  const std::vector<Vec3>* positions_ = nullptr;
  const TetMesh* mesh_ = nullptr;
  std::vector<std::array<Vec3, 2>> boxes_;  // #C bounding boxes, a cheap reject before the test
};

}  // namespace ddmesh
