// ddmesh: locating by walking the old mesh's cell adjacency from a nearby start cell.
#pragma once

#include <array>

#include "ddmesh/locate/interleaved_walk.hpp"
#include "ddmesh/locate/locator.hpp"
#include "ddmesh/locate/uniform_grid.hpp"

namespace ddmesh {

// Locating by a visibility walk (visibility_walk, interleaved_walk.hpp). Two ways to pick the
// start cell:
// - kJump ("walk"): jump and walk (Muecke, Saias & Zhu 1996) over a uniform grid of about
//   M = density * N grid cells for N mesh cells, each grid cell holding the mesh cell that
//   contains its center; the walk starts from the grid cell of the query.
// - kLagrangian ("walk-lagrange"): a cell incident to near_vertex, the Lagrangian
//   correspondence between frames (a vertex of the query's new cell was a vertex of the old
//   mesh); the jump grid where there is none.
class WalkLocator final : public PointLocator {
 public:
  enum class Start { kJump, kLagrangian };
  explicit WalkLocator(Start start = Start::kJump, double density = 0.125);

  void build(const std::vector<Vec3>& positions, const TetMesh& mesh, int threads) override;
  int32_t locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const override;
  // Walks kLanes (16) queries at once, one step each in turn, prefetching the next cell of each
  // walk: the cache misses of different walks overlap instead of adding up.
  std::vector<int32_t> locate_all(const std::vector<Vec3>& queries,
                                  const std::vector<int32_t>& near, int threads,
                                  LocateCounters& counters) const override;
  size_t memory_bytes() const override;
  bool uses_near_vertex() const override { return start_ == Start::kLagrangian; }

 private:
  int32_t start_cell(Vec3 q, int32_t near_vertex) const;

  Start start_;
  double density_;
  const std::vector<Vec3>* positions_ = nullptr;
  const TetMesh* mesh_ = nullptr;
  std::vector<int32_t> vertex_cell_;  // #V a cell incident to each vertex (kLagrangian)
  UniformGrid grid_;
  std::vector<int32_t> seeds_;  // per grid cell, the mesh cell containing its center
};

}  // namespace ddmesh
