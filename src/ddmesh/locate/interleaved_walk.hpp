// ddmesh: visibility walks, one at a time or several interleaved so that their cache misses
// overlap. Shared by the walking locators (walk.cpp, region_grid.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "ddmesh/core/geometry.hpp"
#include "ddmesh/locate/locator.hpp"
#include "ddmesh/locate/query_chunks.hpp"

namespace ddmesh {

// Where a visibility walk ended: the cell containing the query, or -1; and the last cell it
// visited (a hull cell when the query is outside).
struct WalkResult {
  int32_t cell;
  int32_t last;
};

// A visibility walk (Devillers, Pion & Teillaud 2002, "Walking in a triangulation") from
// `start` to the cell containing q: from the current cell, cross a face whose plane separates
// it from the query, until no face does (the cell contains the query) or the walk leaves the
// hull (no cell does). In a Delaunay triangulation such a walk always ends. Each visited cell
// counts as an inside test, each move as a walk step.
WalkResult visibility_walk(const std::vector<Vec3>& positions, const TetMesh& mesh, Vec3 q,
                           int32_t start, LocateCounters& counters);

namespace walk {

// One step of a visibility walk: a face of the cell (corners t, neighbors nb) whose plane has
// q strictly (after symbolic perturbation) on its outer side, or -1 when q is inside. The
// face toward `from`, just crossed, is skipped: q is on this side of it.
inline int exit_face(const std::array<Vec3, 4>& t, const std::array<int32_t, 4>& nb, int32_t from,
                     Vec3 q) {
  const std::array<Vec3, 4> d = {t[0] - q, t[1] - q, t[2] - q, t[3] - q};
  for (int i = 0; i < 4; ++i) {
    if (nb[i] == from && from >= 0) continue;
    const auto& f = kOutwardFace[i];
    int side =
        orientation_from_differences(d[f[0]], d[f[2]], d[f[1]], t[f[0]], t[f[2]], t[f[1]], q);
    if (side == 0) side = detail::perturbation_sign(t[f[0]], t[f[2]], t[f[1]]);
    if (side < 0) return i;
  }
  return -1;
}

// Where one interleaved walk is: its query, its cell, the cell it came from, and, once the
// cell's vertices and neighbors are read, those.
struct Lane {
  int64_t query = -1;  // -1: the lane is idle
  Vec3 q;
  int32_t cell = -1, from = -1;
  bool read = false;
  std::array<uint32_t, 4> v;
  std::array<int32_t, 4> nb;
  size_t visited = 0;
};

constexpr int kLanes = 16;
constexpr int32_t kWalking = -2;

// Starts a lane's walk to q from `cell`, prefetching the cell for the lane's next turn.
inline void start(Lane& lane, int64_t query, Vec3 q, int32_t cell, const TetMesh& mesh) {
  lane.query = query;
  lane.q = q;
  lane.cell = cell;
  lane.from = -1;
  lane.read = false;
  lane.visited = 0;
  __builtin_prefetch(&mesh.cells[cell]);
  __builtin_prefetch(&mesh.neighbors[cell]);
}

// One turn of an interleaved walk: read the lane's cell and prefetch its corners, or test the
// cell and step on, prefetching the next one. Returns kWalking, or where the walk ended: the
// cell containing the query, -1 outside the hull (lane.cell is then the last cell visited).
inline int32_t turn(Lane& lane, const std::vector<Vec3>& P, const TetMesh& mesh,
                    LocateCounters& counters) {
  if (!lane.read) {
    lane.v = mesh.cells[lane.cell];
    lane.nb = mesh.neighbors[lane.cell];
    for (uint32_t k : lane.v) __builtin_prefetch(&P[k]);
    lane.read = true;
    return kWalking;
  }
  if (++lane.visited > mesh.size())  // not a Delaunay mesh: the plain walk decides
    return visibility_walk(P, mesh, lane.q, lane.cell, counters).cell;
  ++counters.inside_tests;
  const int exit = exit_face({P[lane.v[0]], P[lane.v[1]], P[lane.v[2]], P[lane.v[3]]}, lane.nb,
                             lane.from, lane.q);
  if (exit < 0) return lane.cell;
  if (lane.nb[exit] < 0) return -1;
  lane.from = lane.cell;
  lane.cell = lane.nb[exit];
  lane.read = false;
  ++counters.walk_steps;
  __builtin_prefetch(&mesh.cells[lane.cell]);
  __builtin_prefetch(&mesh.neighbors[lane.cell]);
  return kWalking;
}

// Walks kLanes queries at a time, one turn each in turn. next(k, lane) starts lane k's next
// walk (start()) or leaves it idle (lane.query = -1) when none is left; done(k, lane, cell)
// gets each walk's end, before next() is asked for the lane's next walk.
template <class Next, class Done>
void interleave(const std::vector<Vec3>& P, const TetMesh& mesh, Next&& next, Done&& done,
                LocateCounters& counters) {
  std::array<Lane, kLanes> lanes;
  for (int k = 0; k < kLanes; ++k) next(k, lanes[k]);
  for (bool active = true; active;) {
    active = false;
    for (int k = 0; k < kLanes; ++k) {
      Lane& lane = lanes[k];
      if (lane.query < 0) continue;
      active = true;
      const int32_t found = turn(lane, P, mesh, counters);
      if (found == kWalking) continue;
      done(k, lane, found);
      next(k, lane);
    }
  }
}

// Every query's cell, by interleaved walks on `threads` threads, query i walking from
// start(q, i). Non-finite queries are in no cell (-1).
template <class Start>
std::vector<int32_t> locate_by_walks(const std::vector<Vec3>& P, const TetMesh& mesh,
                                     const std::vector<Vec3>& queries, int threads,
                                     LocateCounters& counters, Start&& start_cell) {
  const int64_t n = int64_t(queries.size());
  std::vector<int32_t> cells(n, -1);
  auto walk_chunk = [&](int64_t begin, int64_t end, LocateCounters& local) {
    int64_t i = begin;
    // Gives a lane its next finite query, if any is left.
    auto next = [&](int, Lane& lane) {
      lane.query = -1;
      while (i < end && !is_finite(queries[i])) ++i;
      if (i == end) return;
      start(lane, i, queries[i], start_cell(queries[i], i), mesh);
      ++i;
    };
    auto done = [&](int, const Lane& lane, int32_t cell) { cells[lane.query] = cell; };
    interleave(P, mesh, next, done, local);
  };
  for_each_query_chunk(n, threads, counters, walk_chunk);
  return cells;
}

}  // namespace walk

}  // namespace ddmesh
