// ddmesh: locating by walking the old mesh's cell adjacency from a nearby start cell.
#pragma once

#include <array>

#include "ddmesh/locate/locator.hpp"

namespace ddmesh {

// A visibility walk (Devillers, Pion & Teillaud 2002, "Walking in a triangulation"): from
// the current cell, cross a face whose plane separates it from the query, until no face
// does (the cell contains the query) or the walk leaves the hull (no cell does). In a
// Delaunay triangulation such a walk always ends. The start cell is a cell incident to
// near_vertex (the Lagrangian correspondence between frames: a vertex of the query's new
// cell was a vertex of the old mesh), or, without one, the seed cell of a coarse uniform
// grid over the mesh ("jump and walk", Muecke, Saias & Zhu 1996). Each visited cell counts
// as an inside test; each move as a walk step.
class WalkLocator final : public PointLocator {
 public:
  void build(const std::vector<Vec3>& positions, const TetMesh& mesh) override;
  int32_t locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const override;
  size_t memory_bytes() const override;

 private:
  int32_t seed_cell(Vec3 q) const;

  const std::vector<Vec3>* positions_ = nullptr;
  const TetMesh* mesh_ = nullptr;
  std::vector<int32_t> vertex_cell_;  // #V a cell incident to each vertex
  // The jump grid: about one grid cell per 16 mesh cells, each with a mesh cell near it.
  Vec3 lo_, scale_;
  std::array<int64_t, 3> res_{};
  std::vector<int32_t> seeds_;
};

}  // namespace ddmesh
