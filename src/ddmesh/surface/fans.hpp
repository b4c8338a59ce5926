// ddmesh: where a surface pinches, the faces at a vertex form two or more fans (faces joined
// across the edges at the vertex). Shared by material_stats and repair_pinched_vertices.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ddmesh {

// Root of x in the union-find forest `parent` (path halving).
inline uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// A surface face seen from one of its corners: a and b are the ends of the face's edge
// opposite the corner (its link edge).
struct CornerLink {
  uint64_t key;  // corner vertex << 32 | what else tells surfaces apart (a material)
  uint32_t a, b;
};

// The keys around which the faces form two or more fans: faces that share an edge at the
// corner share an end of their link edges.
//   links         one per face corner; corner vertices below `vertex_count`
//   threads       the threads that look at the corners (the same keys on any number)
// Returns the pinched keys, by increasing corner vertex, then key.
std::vector<uint64_t> pinched_keys(std::vector<CornerLink> links, size_t vertex_count,
                                   int threads = 1);

}  // namespace ddmesh
