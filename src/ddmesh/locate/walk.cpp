#include "ddmesh/locate/walk.hpp"

#include <algorithm>
#include <cmath>

#include "ddmesh/error.hpp"
#include "ddmesh/geometry.hpp"

namespace ddmesh {

WalkLocator::WalkLocator(Start start, double density) : start_(start), density_(density) {
  if (!(density > 0) || !std::isfinite(density))
    throw InputError("the walk's grid density must be a positive number");
}

namespace {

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

}  // namespace

WalkResult visibility_walk(const std::vector<Vec3>& P, const TetMesh& mesh, Vec3 q, int32_t cell,
                           LocateCounters& counters) {
  int32_t from = -1;
  // Every step crosses a face toward the query, so a walk in a Delaunay mesh never revisits
  // a cell; the bound only guards against a mesh that is not Delaunay.
  for (size_t visited = 0; visited <= mesh.size(); ++visited) {
    ++counters.inside_tests;
    const auto& v = mesh.cells[cell];
    const auto& nb = mesh.neighbors[cell];
    const int exit = exit_face({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, nb, from, q);
    if (exit < 0) return {cell, cell};
    if (nb[exit] < 0) return {-1, cell};  // beyond a hull face: outside the convex hull
    from = cell;
    cell = nb[exit];
    ++counters.walk_steps;
  }
  // Not reached on a Delaunay mesh; answer by testing every cell.
  for (size_t c = 0; c < mesh.size(); ++c) {
    const auto& v = mesh.cells[c];
    ++counters.inside_tests;
    if (tetrahedron_contains({P[v[0]], P[v[1]], P[v[2]], P[v[3]]}, q))
      return {int32_t(c), int32_t(c)};
  }
  return {-1, cell};
}

namespace {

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
inline void start_walk(Lane& lane, int64_t query, Vec3 q, int32_t cell, const TetMesh& mesh) {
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

}  // namespace

void WalkLocator::build(const std::vector<Vec3>& positions, const TetMesh& mesh) {
  positions_ = &positions;
  mesh_ = &mesh;
  const int64_t n = int64_t(mesh.size());
  seeds_.clear();
  vertex_cell_.clear();
  if (n == 0) return;
  if (start_ == Start::kLagrangian) {
    vertex_cell_.assign(positions.size(), -1);
    for (int64_t c = 0; c < n; ++c)
      for (uint32_t v : mesh.cells[c]) vertex_cell_[v] = int32_t(c);
  }

  grid_ = UniformGrid::around(positions, density_ * double(n));
  check_locator_memory(double(grid_.cell_count()) * sizeof(int32_t),
                       "the walk's seed grid of " + std::to_string(grid_.cell_count()) + " cells");
  // Seed each grid cell with the mesh cell containing its center, walking from the seed of
  // the grid cell before it: first down the x = 0 column of every row, then along the rows
  // in parallel, kLanes rows at a time with their walks interleaved (see locate_all). Each
  // walk is short, as consecutive centers are one grid cell apart.
  const auto& res = grid_.res;
  seeds_.assign(size_t(grid_.cell_count()), 0);
  LocateCounters ignored;
  int32_t at = 0;
  for (int64_t z = 0; z < res[2]; ++z)
    for (int64_t y = 0; y < res[1]; ++y)
      seeds_[grid_.index(0, y, z)] = at =
          visibility_walk(positions, mesh, grid_.center(0, y, z), at, ignored).last;
  const int64_t rows = res[1] * res[2];
#pragma omp parallel for schedule(dynamic, 1)
  for (int64_t first = 0; first < rows; first += kLanes) {
    LocateCounters c;
    std::array<Lane, kLanes> lanes;
    std::array<int64_t, kLanes> x{}, y{}, z{};
    for (int k = 0; k < kLanes; ++k) {
      const int64_t row = first + k;
      if (row >= rows || res[0] == 1) continue;
      y[k] = row % res[1], z[k] = row / res[1], x[k] = 1;
      start_walk(lanes[k], 1, grid_.center(1, y[k], z[k]), seeds_[grid_.index(0, y[k], z[k])],
                 mesh);
    }
    for (bool active = true; active;) {
      active = false;
      for (int k = 0; k < kLanes; ++k) {
        Lane& lane = lanes[k];
        if (lane.query < 0) continue;
        active = true;
        if (turn(lane, positions, mesh, c) == kWalking) continue;
        seeds_[grid_.index(x[k], y[k], z[k])] = lane.cell;  // inside, or the hull cell nearest
        if (++x[k] < res[0])
          start_walk(lane, x[k], grid_.center(x[k], y[k], z[k]), lane.cell, mesh);
        else
          lane.query = -1;
      }
    }
  }
}

int32_t WalkLocator::start_cell(Vec3 q, int32_t near_vertex) const {
  const bool lagrangian = start_ == Start::kLagrangian && near_vertex >= 0;
  return lagrangian ? vertex_cell_[near_vertex] : seeds_[grid_.index(q)];
}

int32_t WalkLocator::locate(Vec3 q, int32_t near_vertex, LocateCounters& counters) const {
  if (seeds_.empty() || !is_finite(q)) return -1;
  return visibility_walk(*positions_, *mesh_, q, start_cell(q, near_vertex), counters).cell;
}

std::vector<int32_t> WalkLocator::locate_all(const std::vector<Vec3>& queries,
                                             const std::vector<int32_t>& near, int threads,
                                             LocateCounters& counters) const {
  const int64_t n = int64_t(queries.size());
  std::vector<int32_t> cells(n, -1);
  if (seeds_.empty()) return cells;
  const auto& P = *positions_;
  const auto& mesh = *mesh_;
  constexpr int64_t kChunk = 4096;
  uint64_t tests = 0, steps = 0;
#pragma omp parallel num_threads(threads) reduction(+ : tests, steps)
  {
    LocateCounters local;
#pragma omp for schedule(dynamic, 1)
    for (int64_t begin = 0; begin < n; begin += kChunk) {
      const int64_t end = std::min(n, begin + kChunk);
      int64_t next = begin;
      std::array<Lane, kLanes> lanes;
      // Gives a lane its next finite query, if any is left.
      auto take = [&](Lane& lane) {
        lane.query = -1;
        while (next < end && !is_finite(queries[next])) ++next;
        if (next == end) return;
        const Vec3 q = queries[next];
        start_walk(lane, next, q, start_cell(q, near.empty() ? -1 : near[next]), mesh);
        ++next;
      };
      for (Lane& lane : lanes) take(lane);
      for (bool active = true; active;) {
        active = false;
        for (Lane& lane : lanes) {
          if (lane.query < 0) continue;
          active = true;
          const int32_t found = turn(lane, P, mesh, local);
          if (found == kWalking) continue;
          cells[lane.query] = found;
          take(lane);
        }
      }
    }
    tests += local.inside_tests;
    steps += local.walk_steps;
  }
  counters.inside_tests += tests;
  counters.walk_steps += steps;
  return cells;
}

size_t WalkLocator::memory_bytes() const {
  return vertex_cell_.capacity() * sizeof(int32_t) + seeds_.capacity() * sizeof(int32_t);
}

}  // namespace ddmesh
