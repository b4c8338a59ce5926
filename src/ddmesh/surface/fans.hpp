// ddmesh: a surface's faces seen from their corners. Where it pinches, the faces at a vertex
// form two or more fans (faces joined across the edges at the vertex); where an edge is
// non-manifold, more than two faces meet at it. Shared by material_stats and the repair.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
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

// Corner links grouped by corner vertex, each vertex's by key: its links from start[v] to
// start[v + 1].
struct GroupedLinks {
  std::vector<CornerLink> links;
  std::vector<uint32_t> start;
};
// links: one per face corner, corner vertices below `vertex_count`; on `threads` threads.
GroupedLinks group_links(std::vector<CornerLink> links, size_t vertex_count, int threads = 1);

// The keys around which the faces form two or more fans: faces that share an edge at the
// corner share an end of their link edges. The same keys on any number of threads, by
// increasing corner vertex, then key.
std::vector<uint64_t> pinched_keys(const GroupedLinks& grouped, int threads = 1);
inline std::vector<uint64_t> pinched_keys(std::vector<CornerLink> links, size_t vertex_count,
                                          int threads = 1) {
  return pinched_keys(group_links(std::move(links), vertex_count, threads), threads);
}

// The edges (low vertex, high vertex) of more than two faces of one key: an end of more than
// two of the key's link edges at the edge's other end. Each once, in order, the same on any
// number of threads.
std::vector<std::pair<uint32_t, uint32_t>> overfull_edges(const GroupedLinks& grouped,
                                                          int threads = 1);

}  // namespace ddmesh
