// ddmesh: the region grid: grid cells that lie inside one material region know its label, so
// most queries are labeled without locating their mesh cell; the others walk.
#pragma once

#include <cstdint>
#include <vector>

#include "ddmesh/locate/locator.hpp"
#include "ddmesh/locate/material_regions.hpp"
#include "ddmesh/locate/uniform_grid.hpp"

namespace ddmesh {

// A uniform grid of about M = density * N grid cells over the old mesh (N cells), with its
// material regions (material_regions.hpp): a query in a grid cell that lies in one region
// gets its label with no inside test; a query in a mixed grid cell walks from the grid cell's
// seed, as `walk` does. label_all gives the same labels as locating every query would;
// locate() and locate_all() walk.
class RegionGrid final : public PointLocator {
 public:
  explicit RegionGrid(double density = 2);

  void build(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads) override;
  int32_t locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const override;
  std::vector<int32_t> locate_all(const std::vector<Vec3>& queries,
                                  const std::vector<int32_t>& near, int threads,
                                  LocateCounters& counters) const override;
  std::vector<Label> label_all(const std::vector<Vec3>& queries, const std::vector<int32_t>& near,
                               const std::vector<Label>& old_labels, int threads,
                               LocateCounters& counters) const override;
  size_t memory_bytes() const override;

  // The fraction of grid cells whose region is known (not mixed).
  double known_fraction() const { return regions_.known_fraction(); }

 private:
  double density_;
  const std::vector<Vec3>* positions_ = nullptr;
  const TetMesh* mesh_ = nullptr;
  UniformGrid grid_;
  MaterialRegions regions_;
};

}  // namespace ddmesh
