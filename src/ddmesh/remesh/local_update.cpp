#include "ddmesh/remesh/local_update.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <numeric>
#include <unordered_map>

#include "ddmesh/core/bucket_sort.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/core/stopwatch.hpp"
#include "ddmesh/remesh/canonical.hpp"

namespace ddmesh {

namespace {

using Cell = std::array<uint32_t, 4>;
using Triple = std::array<uint32_t, 3>;

struct TripleHash {
  size_t operator()(const Triple& t) const {
    uint64_t h = t[0] * 0x9E3779B97F4A7C15ull;
    h = (h ^ t[1]) * 0xC2B2AE3D27D4EB4Full;
    h = (h ^ t[2]) * 0x165667B19E3779F9ull;
    return size_t(h ^ (h >> 32));
  }
};

// The face of a cell opposite its corner i: its vertices (mapped by `to`) sorted, and whether
// (sorted face, corner i) is an odd permutation of the cell. Two cells sharing a face see it
// with opposite parities; a cell on the same side of it as another, with the same parity.
struct OrientedFace {
  Triple v;
  bool odd;
};

template <typename Map>
OrientedFace face_of(const Cell& cell, int i, Map to) {
  Triple f;
  for (int j = 0, k = 0; j < 4; ++j)
    if (j != i) f[k++] = to(cell[j]);
  bool odd = (3 - i) % 2 == 1;  // moving corner i last passes the 3 - i corners after it
  for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {0, 1}})
    if (f[a] > f[b]) {
      std::swap(f[a], f[b]);
      odd = !odd;
    }
  return {f, odd};
}

// The faces of a mesh by their sorted vertices (open addressing): one side of each, as
// 4 * cell + corner; the other side is the cell's neighbor there. After the mesh changed in
// some slots (GrowingDelaunay::update), `update` adds their cells' faces, each over the entry
// of the same face; a face whose cells all died keeps a stale entry, which `find` recognizes
// (the cell in that slot now lacks the face). A face that lives on has a new cell on the side
// where one died, so its entry is renewed.
class FaceTable {
 public:
  void build(const TetMesh& mesh) {
    mesh_ = &mesh;
    size_t capacity = 16;
    while (capacity < 5 * mesh.size()) capacity *= 2;  // about 2 faces a cell: load under 0.4
    mask_ = capacity - 1;
    entries_ = 0;
    keys_.resize(capacity);
    sides_.assign(capacity, -1);
    for (size_t c = 0; c < mesh.size(); ++c)
      for (int j = 0; j < 4; ++j) {
        const int32_t n = mesh.neighbors[c][j];
        if (n >= 0 && size_t(n) < c) continue;  // the face is there from n already
        const Triple f = face_of(mesh.cells[c], j, [](uint32_t v) { return v; }).v;
        size_t slot = TripleHash{}(f)&mask_;
        while (sides_[slot] >= 0) slot = (slot + 1) & mask_;
        keys_[slot] = f;
        sides_[slot] = int32_t(4 * c + j);
        ++entries_;
      }
  }
  void update(const std::vector<int32_t>& cells) {
    // build leaves the load at most 0.5 (hull faces are entries of their own): up to 0.7 here
    if (10 * (entries_ + 4 * cells.size()) > 7 * keys_.size()) return build(*mesh_);
    for (int32_t c : cells)
      for (int j = 0; j < 4; ++j) {
        const Triple f = face_of(mesh_->cells[c], j, [](uint32_t v) { return v; }).v;
        size_t slot = TripleHash{}(f)&mask_;
        while (sides_[slot] >= 0 && keys_[slot] != f) slot = (slot + 1) & mask_;
        entries_ += sides_[slot] < 0;
        keys_[slot] = f;
        sides_[slot] = 4 * c + j;
      }
  }
  // One side of face f, or -1 when no cell has it.
  int32_t find(const Triple& f) const {
    for (size_t slot = TripleHash{}(f)&mask_; sides_[slot] >= 0; slot = (slot + 1) & mask_)
      if (keys_[slot] == f) {
        const int32_t c = sides_[slot] / 4;
        const bool live =
            size_t(c) < mesh_->size() &&
            face_of(mesh_->cells[c], sides_[slot] % 4, [](uint32_t v) { return v; }).v == f;
        return live ? sides_[slot] : -1;
      }
    return -1;
  }

 private:
  const TetMesh* mesh_ = nullptr;
  std::vector<Triple> keys_;
  std::vector<int32_t> sides_;
  size_t mask_ = 0, entries_ = 0;
};

// A face between the cavity and the rest: a kept cell's (or the hull's), and the cavity's new
// cell on its other side once found.
struct BoundaryFace {
  int32_t kept;            // the old cell outside the cavity, -1 on the hull
  int8_t kept_face;        // the face's index in it
  bool inner_odd;          // the parity (face_of) with which the new cell inside sees it
  Triple face;             // its local vertices, sorted
  int32_t inner = -1;      // the local cell inside
  int8_t inner_face = -1;  // the face's index in it
  bool passed = false;     // passed check_boundary with this inner cell
};

class LocalUpdate {
 public:
  LocalUpdate(const std::vector<Vec3>& old_positions, const TetMesh& old_mesh,
              const std::vector<Vec3>& positions, const std::vector<int32_t>& old_index,
              const OldCellOf& old_cell_of, double max_dead_share, int threads,
              LocalUpdateStats& stats)
      : old_positions_(old_positions),
        old_(old_mesh),
        positions_(positions),
        old_index_(old_index),
        old_cell_of_(old_cell_of),
        max_dead_(size_t(max_dead_share * double(old_mesh.size()))),
        threads_(std::max(1, threads)),
        stats_(stats) {}

  std::optional<Tetrahedralization> run();

 private:
  enum class Round { kDone, kGrown, kFailed };
  static constexpr int kMaxRounds = 16;

  bool fail(const char* why) {
    stats_.fallback = why;
    return false;
  }
  void kill(int32_t c) {
    if (!dead_[c]) dead_[c] = 1, dead_list_.push_back(c);
  }
  // This frame's position of an old vertex that was not removed.
  const Vec3& at(uint32_t old_vertex) const { return positions_[new_index_[old_vertex]]; }
  bool removed(uint32_t old_vertex) const { return new_index_[old_vertex] < 0; }
  // Whether old cell c, at this frame's positions, is positive and holds p in its sphere.
  bool holds(int32_t c, const Vec3& p) const;
  // The vertex of old cell u opposite its neighbor c.
  uint32_t apex(int32_t u, int32_t c) const;

  bool map_points();
  bool mark_changed_cells();
  void kill_conflicts(int32_t start, const Vec3& p, int64_t star, int slack);
  bool mark_conflicts();
  bool not_local_delaunay(int32_t c) const;
  void pad(size_t first);
  void kill_not_local_delaunay(int32_t c);
  Round triangulate_cavity();
  void collect_cavity_points();
  void find_boundary(bool retriangulated);
  Round fill_cavity();
  Round cover_points();
  Round check_boundary();
  // The cavity's new cells, canonically rotated, in the order of their sorted vertices.
  struct CavityCells {
    std::vector<Cell> cells;
    std::vector<std::array<int32_t, 4>> refs;     // neighbors: kept c, cavity k as -2 - k, hull -1
    std::vector<std::array<uint32_t, 4>> tuples;  // sorted vertices, increasing
    std::vector<int32_t> rank;                    // the place of cavity_cells_[k] among them
  };
  CavityCells cavity_in_order() const;
  bool place_cells(const CavityCells& cavity, TetMesh& mesh, std::vector<int32_t>& old_place,
                   std::vector<int32_t>& cavity_place) const;
  void splice(Tetrahedralization& out) const;

  const std::vector<Vec3>& old_positions_;
  const TetMesh& old_;
  const std::vector<Vec3>& positions_;
  const std::vector<int32_t>& old_index_;
  const OldCellOf& old_cell_of_;
  const size_t max_dead_;
  const int threads_;
  LocalUpdateStats& stats_;
  RemeshParts parts_;  // the cavity's local triangulations, summed

  std::vector<int32_t> new_index_;  // #V_old each old point's index now, -1 if removed
  std::vector<uint8_t> moved_;      // #V_old whether it moved
  std::vector<uint32_t> inserted_;  // the points without an old index
  std::vector<uint8_t> dead_;       // #C_old whether the cell is in the cavity
  std::vector<int32_t> dead_list_;  // the cavity's cells
  std::vector<uint32_t> seen_;      // #C_old the last search that saw each cell
  uint32_t stamp_ = 0;

  // The cavity's points (they only grow, round by round), their triangulation, its boundary.
  std::vector<uint32_t> local_points_;  // each local vertex's index now
  std::vector<Vec3> local_positions_;   // each local vertex's position
  std::vector<int32_t> local_of_;       // #V each point's local index, -1 if none
  size_t dead_collected_ = 0;           // the cavity's cells whose points are local
  GrowingDelaunay local_dt_;
  TetMesh local_;  // local_dt_'s cells, over local indices
  FaceTable local_faces_;
  std::vector<int32_t> placed_;   // the local cells the last insertion made or moved
  std::vector<uint8_t> changed_;  // #C_local: whether the last insertion changed the cell
  std::vector<BoundaryFace> boundary_;
  size_t bounded_ = 0;                  // the cavity's cells whose faces boundary_ has seen
  std::vector<int32_t> face_boundary_;  // 4 #C_local: the boundary face, or -1
  std::vector<int32_t> in_cavity_;      // #C_local: place among the cavity's cells, or -1
  std::vector<int32_t> cavity_cells_;   // the local cells inside the cavity
};

bool LocalUpdate::holds(int32_t c, const Vec3& p) const {
  const Cell& t = old_.cells[c];
  for (uint32_t v : t)
    if (removed(v)) return false;
  const Vec3 &a = at(t[0]), &b = at(t[1]), &d = at(t[2]), &e = at(t[3]);
  return orientation(a, b, d, e) > 0 && in_perturbed_sphere(a, b, d, e, p);
}

uint32_t LocalUpdate::apex(int32_t u, int32_t c) const {
  return old_.cells[u][old_.face_towards(u, c)];
}

bool LocalUpdate::map_points() {
  new_index_.assign(old_positions_.size(), -1);
  for (size_t i = 0; i < positions_.size(); ++i) {
    const int32_t o = old_index_[i];
    if (o < 0)
      inserted_.push_back(uint32_t(i));
    else
      new_index_[o] = int32_t(i);
  }
  moved_.assign(old_positions_.size(), 0);
  for (size_t o = 0; o < old_positions_.size(); ++o)
    if (new_index_[o] >= 0) {
      const Vec3 &p = old_positions_[o], &q = positions_[new_index_[o]];
      moved_[o] = p.x != q.x || p.y != q.y || p.z != q.z;
    }
  dead_.assign(old_.size(), 0);
  seen_.assign(old_.size(), 0);
  return true;
}

// The cells a removed or moved vertex touches: dead when they lost a vertex, are no longer
// positive, or fail the local Delaunay test across a face (both cells then). The test is
// symmetric (the same five points), so a face between two positive changed cells is tested
// from the lower one only. In chunks of cells over the threads, each chunk listing its cells
// in the serial order and the lists taken in chunk order, so the cavity does not depend on
// the thread count.
bool LocalUpdate::mark_changed_cells() {
  constexpr int32_t kChunk = 1 << 15;
  enum : uint8_t { kSame, kDying, kPositive };  // status of each old cell
  const int32_t n = int32_t(old_.size()), chunks = (n + kChunk - 1) / kChunk;
  std::vector<uint8_t> status(old_.size(), kSame), hull_moved(static_cast<size_t>(chunks), 0);
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int32_t k = 0; k < chunks; ++k)
    for (int32_t c = k * kChunk; c < std::min(n, (k + 1) * kChunk); ++c) {
      const Cell& t = old_.cells[c];
      bool lost = false, moved = false;
      for (uint32_t v : t) lost |= removed(v), moved |= moved_[v] != 0;
      if (!lost && !moved) continue;
      for (int i = 0; i < 4; ++i)  // the hull's points must stay where they were
        if (old_.neighbors[c][i] < 0)
          for (int j = 0; j < 4; ++j)
            if (j != i && (removed(t[j]) || moved_[t[j]])) hull_moved[k] = 1;
      status[c] =
          lost || orientation(at(t[0]), at(t[1]), at(t[2]), at(t[3])) <= 0 ? kDying : kPositive;
    }
  if (std::count(hull_moved.begin(), hull_moved.end(), 1)) return fail("the convex hull changed");
  // The cells that die, counted once each as they are found: past max_dead_ the update gives
  // up at once, with the reason run() would give after them all (a jittered motion moves every
  // point, and testing every cell's faces only to fall back cost more than the rebuild saved).
  std::atomic<size_t> dead(size_t(std::count(status.begin(), status.end(), kDying)));
  std::vector<std::atomic<uint8_t>> counted(old_.size());  // a cell not kDying, counted
  const auto count = [&](int32_t c) {
    if (status[c] != kDying && !counted[c].exchange(1, std::memory_order_relaxed))
      dead.fetch_add(1, std::memory_order_relaxed);
  };
  std::vector<std::vector<int32_t>> dying(static_cast<size_t>(chunks));
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int32_t k = 0; k < chunks; ++k)
    for (int32_t c = k * kChunk; c < std::min(n, (k + 1) * kChunk); ++c) {
      if (status[c] == kDying) dying[k].push_back(c);
      if (status[c] != kPositive) continue;
      if (dead.load(std::memory_order_relaxed) > max_dead_) break;
      const Cell& t = old_.cells[c];
      for (int i = 0; i < 4; ++i) {
        const int32_t u = old_.neighbors[c][i];
        if (u < 0 || (u < c && status[u] == kPositive)) continue;
        const uint32_t q = apex(u, c);
        if (!removed(q) && in_perturbed_sphere(at(t[0]), at(t[1]), at(t[2]), at(t[3]), at(q))) {
          dying[k].push_back(c), dying[k].push_back(u);
          count(c), count(u);
        }
      }
    }
  if (dead > max_dead_) return fail("the cavity is too large");
  for (const std::vector<int32_t>& cells : dying)
    for (int32_t c : cells) kill(c);
  return true;
}

// Kills the cells whose circumsphere holds p, searched from `start` across the faces of the
// cells that hold it (Bowyer-Watson), of the cells of old vertex `star` (p's own, if any), and
// of every cell fewer than `slack` steps from the start.
void LocalUpdate::kill_conflicts(int32_t start, const Vec3& p, int64_t star, int slack) {
  if (++stamp_ == 0) std::fill(seen_.begin(), seen_.end(), 0), stamp_ = 1;
  std::vector<std::pair<int32_t, int>> queue{{start, 0}};
  seen_[start] = stamp_;
  for (size_t k = 0; k < queue.size(); ++k) {
    const auto [x, depth] = queue[k];
    for (int32_t u : old_.neighbors[x]) {
      if (u < 0 || seen_[u] == stamp_) continue;
      seen_[u] = stamp_;
      const Cell& t = old_.cells[u];
      const bool own = std::find(t.begin(), t.end(), uint32_t(star)) != t.end();
      const bool conflict = !own && holds(u, p);
      if (conflict) kill(u);
      if (own || conflict || depth + 1 < slack) queue.push_back({u, depth + 1});
    }
  }
}

// The old cells in conflict with each inserted point, from the old cell that contains it.
bool LocalUpdate::mark_conflicts() {
  for (uint32_t i : inserted_) {
    const int32_t start = old_cell_of_(positions_[i]);
    if (start < 0) return fail("an inserted point is outside the old mesh");
    kill(start);
    kill_conflicts(start, positions_[i], -1, 0);
  }
  return true;
}

// The points of the cavity's cells not yet local, and (the first time) the inserted points.
void LocalUpdate::collect_cavity_points() {
  auto add = [&](uint32_t v) {
    if (local_of_[v] < 0) {
      local_of_[v] = int32_t(local_points_.size());
      local_points_.push_back(v);
      local_positions_.push_back(positions_[v]);
    }
  };
  if (dead_collected_ == 0)
    for (uint32_t i : inserted_) add(i);
  for (; dead_collected_ < dead_list_.size(); ++dead_collected_)
    for (uint32_t o : old_.cells[dead_list_[dead_collected_]])
      if (!removed(o)) add(uint32_t(new_index_[o]));
}

// The cavity's boundary faces, and the local cells that have them.
void LocalUpdate::find_boundary(bool retriangulated) {
  size_t known = 0;  // the faces whose kept cell is still out of the cavity stay
  for (const BoundaryFace& b : boundary_)
    if (b.kept < 0 || !dead_[b.kept]) boundary_[known++] = b;
  boundary_.resize(known);
  const auto to_local = [&](uint32_t o) { return uint32_t(local_of_[new_index_[o]]); };
  for (; bounded_ < dead_list_.size(); ++bounded_) {  // the faces of the cells taken in since
    const int32_t d = dead_list_[bounded_];
    for (int i = 0; i < 4; ++i) {
      const int32_t u = old_.neighbors[d][i];
      if (u >= 0 && dead_[u]) continue;
      BoundaryFace b{u, -1, false, {}};
      if (u >= 0) {
        b.kept_face = int8_t(old_.face_towards(u, d));
        const OrientedFace f = face_of(old_.cells[u], b.kept_face, to_local);
        b.face = f.v, b.inner_odd = !f.odd;
      } else {
        const OrientedFace f = face_of(old_.cells[d], i, to_local);
        b.face = f.v, b.inner_odd = f.odd;
      }
      boundary_.push_back(b);
    }
  }
  face_boundary_.assign(4 * local_.size(), -1);
  for (size_t id = 0; id < boundary_.size(); ++id) {
    BoundaryFace& b = boundary_[id];
    const bool changed =
        b.inner < 0 || (retriangulated && (size_t(b.inner) >= local_.size() || changed_[b.inner]));
    if (changed) {  // a face new since the last round is lost too (inner -1)
      b.passed = false;
      // Of the face's local cells, on either side, the one that sees it as the cavity does is
      // inside.
      b.inner = -1;
      if (const int32_t side = local_faces_.find(b.face); side >= 0) {
        const int32_t c = side / 4, n = local_.neighbors[c][side % 4];
        const bool odd = face_of(local_.cells[c], side % 4, [](uint32_t v) { return v; }).odd;
        if (odd == b.inner_odd)
          b.inner = c, b.inner_face = int8_t(side % 4);
        else if (n >= 0)
          b.inner = n, b.inner_face = int8_t(local_.face_towards(n, c));
      }
    }
    if (b.inner < 0) continue;  // lost: the round grows the cavity and looks no further
    face_boundary_[4 * b.inner + b.inner_face] = int32_t(id);
    if (const int32_t n = local_.neighbors[b.inner][b.inner_face]; n >= 0)
      face_boundary_[4 * n + local_.face_towards(n, b.inner)] = int32_t(id);
  }
}

// The local cells inside the cavity: from the boundary's inner cells, across every other face.
LocalUpdate::Round LocalUpdate::fill_cavity() {
  in_cavity_.assign(local_.size(), -1);
  cavity_cells_.clear();
  auto add = [&](int32_t c) {
    if (in_cavity_[c] < 0)
      in_cavity_[c] = int32_t(cavity_cells_.size()), cavity_cells_.push_back(c);
  };
  for (const BoundaryFace& b : boundary_) add(b.inner);
  for (size_t k = 0; k < cavity_cells_.size(); ++k) {
    const int32_t c = cavity_cells_[k];
    for (int j = 0; j < 4; ++j) {
      const int32_t b = face_boundary_[4 * c + j];
      if (b >= 0) {
        if (boundary_[b].inner != c) return fail("the cavity is not a manifold"), Round::kFailed;
        continue;
      }
      const int32_t n = local_.neighbors[c][j];
      if (n < 0) return fail("the cavity leaks out of its points' hull"), Round::kFailed;
      add(n);
    }
  }
  return cover_points();
}

// Every point of the cavity must be a vertex of its new cells or of the kept ones; a point
// that moved out of its cavity takes the cells in conflict with it into the cavity.
LocalUpdate::Round LocalUpdate::cover_points() {
  std::vector<uint8_t> covered(local_points_.size(), 0);
  for (int32_t c : cavity_cells_)
    for (uint32_t v : local_.cells[c]) covered[v] = 1;
  if (std::find(covered.begin(), covered.end(), 0) == covered.end()) return Round::kDone;
  for (const BoundaryFace& b : boundary_)
    if (b.kept >= 0)
      for (uint32_t o : old_.cells[b.kept])
        if (!removed(o) && local_of_[new_index_[o]] >= 0) covered[local_of_[new_index_[o]]] = 1;
  // Points that left their cavity: the cells in conflict with them near where they are now
  // (the old cell there) and near their old cells, searched farther while none is found (the
  // cell that holds such a point now can be a few layers of cavity away from where it was).
  const size_t dead = dead_list_.size();
  std::unordered_map<uint32_t, int32_t> old_cell;  // a cavity cell of each such old point
  for (size_t v = 0; v < covered.size(); ++v)
    if (!covered[v] && old_index_[local_points_[v]] >= 0)
      old_cell.emplace(uint32_t(old_index_[local_points_[v]]), -1);
  for (size_t k = 0; k < dead; ++k)
    for (uint32_t o : old_.cells[dead_list_[k]])
      if (const auto it = old_cell.find(o); it != old_cell.end() && it->second < 0)
        it->second = dead_list_[k];
  for (int slack = 3; slack <= 48 && dead_list_.size() == dead; slack *= 2)
    for (size_t v = 0; v < covered.size(); ++v) {
      if (covered[v]) continue;
      const Vec3& p = positions_[local_points_[v]];
      const int32_t o = old_index_[local_points_[v]];
      if (const int32_t here = old_cell_of_(p); here >= 0)
        kill(here), kill_conflicts(here, p, o, slack);
      if (o >= 0 && old_cell.at(uint32_t(o)) >= 0)
        kill_conflicts(old_cell.at(uint32_t(o)), p, o, slack);
    }
  if (dead_list_.size() > dead) return Round::kGrown;
  return fail("a point lies outside its cavity"), Round::kFailed;
}

// Whether old cell c has only local vertices but is not a cell of their triangulation.
bool LocalUpdate::not_local_delaunay(int32_t c) const {
  const Cell& t = old_.cells[c];
  Cell local;
  for (int i = 0; i < 4; ++i)
    if ((local[i] = uint32_t(local_of_[new_index_[t[i]]])) == UINT32_MAX) return false;
  const int32_t side = local_faces_.find(face_of(local, 0, [](uint32_t v) { return v; }).v);
  if (side < 0) return true;
  const int32_t a = side / 4, b = local_.neighbors[a][side % 4];
  if (local_.cells[a][side % 4] == local[0]) return false;
  return b < 0 || std::count(local_.cells[b].begin(), local_.cells[b].end(), local[0]) == 0;
}

// Kills kept cell c and, across faces, the kept cells whose vertices are all local but which
// are not cells of the local triangulation: a cell Delaunay among all the points is Delaunay
// among the local ones, so their spheres hold a point and they are dead too. Saves the rounds
// that would find them one layer at a time.
void LocalUpdate::kill_not_local_delaunay(int32_t c) {
  kill(c);
  std::vector<int32_t> stack{c};
  while (!stack.empty()) {
    const int32_t x = stack.back();
    stack.pop_back();
    for (int32_t u : old_.neighbors[x])
      if (u >= 0 && !dead_[u] && not_local_delaunay(u)) kill(u), stack.push_back(u);
  }
}

// Kills the neighbors of the cavity's cells from dead_list_[first] on. Past its first round a
// cavity grows by a thin front (cells beyond a lost face, failing the test or holding a point
// that left), each round a few points more, so it is grown by a layer more: bench remesh, torus
// at 0.94 M cells, 5 rounds instead of 8 and 15% faster, about 1% more cells re-triangulated.
void LocalUpdate::pad(size_t first) {
  const size_t last = dead_list_.size();
  for (size_t k = first; k < last; ++k)
    for (int32_t u : old_.neighbors[dead_list_[k]])
      if (u >= 0) kill(u);
}

// The local Delaunay test across each boundary face; a kept cell failing it joins the cavity.
// A face that passed keeps passing while its cells stay (the same five points).
LocalUpdate::Round LocalUpdate::check_boundary() {
  bool grown = false;
  for (BoundaryFace& b : boundary_) {
    if (b.kept < 0 || b.passed) continue;
    const Cell& t = old_.cells[b.kept];
    const Vec3& p = positions_[local_points_[local_.cells[b.inner][b.inner_face]]];
    if (in_perturbed_sphere(at(t[0]), at(t[1]), at(t[2]), at(t[3]), p))
      kill_not_local_delaunay(b.kept), grown = true;
    else
      b.passed = true;
  }
  return grown ? Round::kGrown : Round::kDone;
}

LocalUpdate::Round LocalUpdate::triangulate_cavity() {
  if (dead_list_.size() > max_dead_) return fail("the cavity is too large"), Round::kFailed;
  const size_t known = local_points_.size();
  collect_cavity_points();
  const bool retriangulated = local_points_.size() > known;
  if (retriangulated) {  // else the triangulation of the last round stands
    Stopwatch clock;
    if (known == 0) {
      if (!local_dt_.insert(local_positions_, 0))
        return fail("two points coincide"), Round::kFailed;
      if (!local_dt_.is_3d()) return fail("the cavity's points are flat"), Round::kFailed;
      local_dt_.cells(local_);
      parts_.triangulate += clock.lap();
      local_faces_.build(local_);
      changed_.assign(local_.size(), 1);
    } else {  // a few points more: only the cells around them change
      if (!local_dt_.update(local_positions_, known, local_, placed_))
        return fail("two points coincide"), Round::kFailed;
      parts_.triangulate += clock.lap();
      local_faces_.update(placed_);
      changed_.assign(local_.size(), 0);
      for (int32_t c : placed_) changed_[c] = 1;
    }
  }
  find_boundary(retriangulated);
  bool grown = false;
  for (const BoundaryFace& b : boundary_)
    if (b.inner < 0) {  // the face is not in the cavity's triangulation: take the cell beyond
      if (b.kept < 0) return fail("a hull face is lost"), Round::kFailed;
      kill_not_local_delaunay(b.kept);
      grown = true;
    }
  if (grown) return Round::kGrown;
  if (const Round r = fill_cavity(); r != Round::kDone) return r;
  return check_boundary();
}

// The cavity's cells over this frame's points, canonically rotated, in the order of their
// sorted vertices; their neighbors as references: a kept old cell c as c, a cavity cell k
// (cells[k]) as -2 - k, the hull as -1.
LocalUpdate::CavityCells LocalUpdate::cavity_in_order() const {
  const size_t n = cavity_cells_.size();
  std::vector<Cell> cells(n);
  std::vector<std::array<int32_t, 4>> refs(n);
  for (size_t k = 0; k < n; ++k) {
    const int32_t c = cavity_cells_[k];
    for (int j = 0; j < 4; ++j) {
      cells[k][j] = local_points_[local_.cells[c][j]];
      const int32_t b = face_boundary_[4 * c + j];
      refs[k][j] = b >= 0 ? boundary_[b].kept : -2 - in_cavity_[local_.neighbors[c][j]];
    }
    canonical_rotation(cells[k], refs[k]);
  }
  struct Keyed {
    std::array<uint32_t, 4> tuple;
    int32_t k;
  };
  std::vector<Keyed> by_tuple(n);
  for (size_t k = 0; k < n; ++k) by_tuple[k] = {sorted_tuple(cells[k]), int32_t(k)};
  bucket_sort(
      by_tuple, positions_.size(), [](const Keyed& x) { return x.tuple[0]; },
      [](const Keyed& x, const Keyed& y) { return x.tuple < y.tuple; });
  CavityCells out;
  out.rank.resize(n);
  for (size_t k = 0; k < n; ++k) out.rank[by_tuple[k].k] = int32_t(k);
  out.cells.resize(n);
  out.refs.resize(n);
  out.tuples.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const int32_t from = by_tuple[k].k;
    out.cells[k] = cells[from];
    out.tuples[k] = by_tuple[k].tuple;
    for (int j = 0; j < 4; ++j) {
      const int32_t r = refs[from][j];
      out.refs[k][j] = r <= -2 ? -2 - out.rank[-2 - r] : r;
    }
  }
  return out;
}

// Places the kept cells (mapped to this frame's points) and the cavity's, each cavity cell
// before the first greater kept cell: old_place and cavity_place, and mesh.cells. In chunks of
// old cells over the threads: a chunk starts after the kept cells before it and the cavity
// cells below the last of them. Returns whether the kept cells were in canonical order; if not,
// the places are any, for canonicalize.
bool LocalUpdate::place_cells(const CavityCells& cavity, TetMesh& mesh,
                              std::vector<int32_t>& old_place,
                              std::vector<int32_t>& cavity_place) const {
  const size_t n_cavity = cavity.cells.size();
  const auto mapped = [&](size_t c) {
    const Cell& o = old_.cells[c];
    return Cell{uint32_t(new_index_[o[0]]), uint32_t(new_index_[o[1]]), uint32_t(new_index_[o[2]]),
                uint32_t(new_index_[o[3]])};
  };
  const auto place_cavity = [&](size_t k, size_t& placed) {
    cavity_place[k] = int32_t(placed);
    mesh.cells[placed++] = cavity.cells[k];
  };
  constexpr size_t kChunk = 1 << 15;
  const size_t chunks = (old_.size() + kChunk - 1) / kChunk;
  std::vector<size_t> first_place(chunks + 1, 0), first_cavity(chunks + 1, 0);
  for (int32_t d : dead_list_) ++first_place[d / kChunk + 1];    // the dead cells of each chunk
  std::vector<std::array<uint32_t, 4>> last_before(chunks + 1);  // last kept tuple before
  for (size_t q = 0; q < chunks; ++q) {
    const size_t begin = q * kChunk, end = std::min(old_.size(), begin + kChunk);
    const size_t kept = end - begin - first_place[q + 1];
    first_place[q + 1] = first_place[q] + kept;
    last_before[q + 1] = last_before[q];
    first_cavity[q + 1] = first_cavity[q];
    for (size_t c = end; kept && c-- > begin;)
      if (!dead_[c]) {
        last_before[q + 1] = sorted_tuple(mapped(c));
        first_cavity[q + 1] = size_t(
            std::lower_bound(cavity.tuples.begin(), cavity.tuples.end(), last_before[q + 1]) -
            cavity.tuples.begin());
        break;
      }
  }
  std::vector<uint8_t> in_order(chunks, 1);
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (size_t q = 0; q < chunks; ++q) {
    size_t k = first_cavity[q], placed = first_place[q] + first_cavity[q];
    std::array<uint32_t, 4> last = last_before[q];
    const size_t end = std::min(old_.size(), (q + 1) * kChunk);
    for (size_t c = q * kChunk; c < end; ++c) {
      if (dead_[c]) continue;
      const Cell m = mapped(c);
      const std::array<uint32_t, 4> t = sorted_tuple(m);
      if (!(m[0] < m[1] && m[1] < std::min(m[2], m[3]) && last < t)) in_order[q] = 0;
      last = t;
      // (bounded for an old mesh out of order)
      for (; k < first_cavity[q + 1] && cavity.tuples[k] < t; ++k) place_cavity(k, placed);
      old_place[c] = int32_t(placed);
      mesh.cells[placed++] = m;
    }
  }
  for (size_t k = first_cavity[chunks], placed = first_place[chunks] + k; k < n_cavity; ++k)
    place_cavity(k, placed);  // the cavity cells above every kept one
  if (std::count(in_order.begin(), in_order.end(), 0) == 0) return true;
  size_t placed = 0;  // the places above assumed the order: any places
  for (size_t c = 0; c < old_.size(); ++c)
    if (!dead_[c]) old_place[c] = int32_t(placed), mesh.cells[placed++] = mapped(c);
  for (size_t k = 0; k < n_cavity; ++k) place_cavity(k, placed);
  return false;
}

// The kept cells and the cavity's new ones, in canonical order (canonicalize). The old mesh is
// canonical and the old points keep their order, so the kept cells stay canonically rotated
// and sorted: only the cavity's cells are rotated and sorted, then merged with them. Should
// the old mesh not be canonical, the whole mesh is canonicalized instead.
void LocalUpdate::splice(Tetrahedralization& out) const {
  Stopwatch clock;
  out.kept.resize(positions_.size());
  std::iota(out.kept.begin(), out.kept.end(), 0u);
  const CavityCells cavity = cavity_in_order();
  const size_t n_cavity = cavity.cells.size();
  TetMesh& mesh = out.mesh;
  mesh.cells.resize(old_.size() - dead_list_.size() + n_cavity);
  mesh.neighbors.resize(mesh.cells.size());
  std::vector<int32_t> old_place(old_.size(), -1), cavity_place(n_cavity);
  const bool canonical = place_cells(cavity, mesh, old_place, cavity_place);
  // The neighbors, now that every cell has its place.
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (size_t c = 0; c < old_.size(); ++c) {
    if (dead_[c]) continue;
    auto& to = mesh.neighbors[old_place[c]];
    for (int j = 0; j < 4; ++j) {
      const int32_t u = old_.neighbors[c][j];
      to[j] = u < 0 ? -1 : old_place[u];  // -1 for the cavity: set below
    }
  }
  for (const BoundaryFace& b : boundary_)
    if (b.kept >= 0)
      mesh.neighbors[old_place[b.kept]][b.kept_face] =
          cavity_place[cavity.rank[in_cavity_[b.inner]]];
  for (size_t q = 0; q < n_cavity; ++q)
    for (int j = 0; j < 4; ++j) {
      const int32_t r = cavity.refs[q][j];
      mesh.neighbors[cavity_place[q]][j] = r == -1  ? -1
                                           : r >= 0 ? old_place[r]
                                                    : cavity_place[-2 - r];
    }
  out.parts.splice = clock.lap();
  if (!canonical) canonicalize(mesh, positions_.size());
  out.parts.canonical = clock.lap();
}

std::optional<Tetrahedralization> LocalUpdate::run() {
  Stopwatch clock;
  // Given up when the moved points already kill too many cells (mark_changed_cells), before
  // the inserted points' conflicts are searched, and after.
  if (!map_points() || !mark_changed_cells() || !mark_conflicts()) return std::nullopt;
  if (dead_list_.size() > max_dead_) return fail("the cavity is too large"), std::nullopt;
  local_of_.assign(positions_.size(), -1);
  Round r = Round::kDone;
  for (stats_.rounds = 0; !dead_list_.empty() && stats_.rounds < kMaxRounds;) {
    ++stats_.rounds;
    const size_t before = dead_list_.size();
    r = triangulate_cavity();
    if (r == Round::kFailed) return std::nullopt;
    if (r == Round::kDone) break;
    if (stats_.rounds >= 2) pad(before);
  }
  if (r == Round::kGrown) return fail("the cavity kept growing"), std::nullopt;
  stats_.dead_cells = dead_list_.size();
  stats_.kept_cells = old_.size() - dead_list_.size();
  Tetrahedralization out;
  out.parts.triangulate = parts_.triangulate;
  out.parts.cavity = clock.lap() - parts_.triangulate;
  splice(out);
  stats_.new_cells = out.mesh.size();
  return out;
}

}  // namespace

std::optional<Tetrahedralization> local_delaunay_update(
    const std::vector<Vec3>& old_positions, const TetMesh& old_mesh,
    const std::vector<Vec3>& positions, const std::vector<int32_t>& old_index,
    const OldCellOf& old_cell_of, double max_dead_share, LocalUpdateStats& stats, int threads) {
  stats = LocalUpdateStats{};
  return LocalUpdate(old_positions, old_mesh, positions, old_index, old_cell_of, max_dead_share,
                     threads, stats)
      .run();
}

}  // namespace ddmesh
