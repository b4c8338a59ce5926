// ddmesh: the compact uniform grid of the thesis (chapter 3.1, after Lagae & Dutre 2008).
#pragma once

#include <array>

#include "ddmesh/locate/locator.hpp"
#include "ddmesh/locate/uniform_grid.hpp"

namespace ddmesh {

// A uniform grid over the mesh's bounding box with M = rho * N grid cells, stored as two
// flat arrays: L, the concatenation of every grid cell's list of overlapping tetrahedra,
// and C, for each grid cell the offset of its list in L (M + 1 entries). A tetrahedron is
// inserted into every grid cell its bounding box overlaps. Offsets are 64-bit, so a mesh
// whose lists hold more than 2^32 entries does not wrap; a build whose lists would not fit
// in half the machine's memory is refused with an InputError.
class CompactGrid final : public PointLocator {
 public:
  explicit CompactGrid(double density = 1.0);

  void build(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads) override;
  int32_t locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const override;
  size_t memory_bytes() const override;

  std::array<int64_t, 3> resolution() const { return grid_.res; }
  uint64_t list_entries() const { return L_.size(); }

 private:
  // Throws InputError when `bytes` exceed half the machine's memory.
  void check_memory(double bytes, double grid_cells, uint64_t entries) const;

  double density_;
  const std::vector<Vec3>* positions_ = nullptr;
  const TetMesh* mesh_ = nullptr;
  UniformGrid grid_;
  std::vector<uint64_t> C_;  // M + 1 offsets into L
  std::vector<uint32_t> L_;  // tetrahedron lists
};

}  // namespace ddmesh
