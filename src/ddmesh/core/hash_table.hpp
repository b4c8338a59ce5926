// ddmesh: the one hash and the one probing rule of ddmesh's hash tables (the faces of
// remesh/face_table.hpp, the cells of sampling/disk_grid.hpp, the position keys of
// sampling/resample.cpp, the points of remesh/delaunay.cpp; remesh/bowyer_watson.cpp's edges
// take the probing with a cheaper hash, said there).
#pragma once

#include <cstddef>
#include <cstdint>

#include "ddmesh/core/random.hpp"

namespace ddmesh {

// A hash of three words: each multiplied by its own odd constant, then mixed once (mix64,
// random.hpp). Cheaper than hash_uniform's mixing of each word, which random numbers need and
// a table does not: dart throwing probes 8 cells a try.
inline uint64_t table_hash(uint64_t a, uint64_t b, uint64_t c) {
  return mix64(a * 0x9e3779b97f4a7c15ull ^ b * 0xc2b2ae3d27d4eb4full ^ c * 0x165667b19e3779f9ull);
}

// Linear probing in a table of mask + 1 slots (a power of two): from hash's slot on, the first
// slot that is empty (empty(slot)) or holds the key (holds(slot)).
template <typename Empty, typename Holds>
size_t probe(uint64_t hash, size_t mask, Empty empty, Holds holds) {
  size_t slot = size_t(hash) & mask;
  while (!empty(slot) && !holds(slot)) slot = (slot + 1) & mask;
  return slot;
}

}  // namespace ddmesh
