#include "ddmesh/remesh/local_update.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <unordered_map>

#include "ddmesh/core/assert.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/core/stopwatch.hpp"
#include "ddmesh/remesh/face_table.hpp"
#include "ddmesh/remesh/splice.hpp"

namespace ddmesh {

namespace {

using Cell = std::array<uint32_t, 4>;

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

  // Gives up, saying why: false, or the failed round.
  bool fail(const char* why) {
    stats_.fallback = why;
    return false;
  }
  Round failed(const char* why) {
    fail(why);
    return Round::kFailed;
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
  Tetrahedralization splice() const;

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
  const auto to_local = [&](uint32_t o) {
    // a boundary face's vertices are a kept cell's (or the unchanged hull's), collected
    DDMESH_ASSERT(!removed(o) && local_of_[new_index_[o]] >= 0);
    return uint32_t(local_of_[new_index_[o]]);
  };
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
        if (boundary_[b].inner != c) return failed("the cavity is not a manifold");
        continue;
      }
      const int32_t n = local_.neighbors[c][j];
      if (n < 0) return failed("the cavity leaks out of its points' hull");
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
  return failed("a point lies outside its cavity");
}

// Whether old cell c has only local vertices but is not a cell of their triangulation.
bool LocalUpdate::not_local_delaunay(int32_t c) const {
  const Cell& t = old_.cells[c];
  Cell local;
  for (int i = 0; i < 4; ++i) {
    DDMESH_ASSERT(!removed(t[i]));  // c is kept: it lost no vertex
    if ((local[i] = uint32_t(local_of_[new_index_[t[i]]])) == UINT32_MAX) return false;
  }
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

// The cavity's first triangulation is most of an update's cost: up to it the cavity may take
// max_dead_ cells, after it twice that, since the rounds that grow it cost little beside the
// rebuild that giving up would take (Enright's test on 1 thread: 40 of its 109 rebuilt frames
// had given up in rounds 2-4, 0.3-9% past max_dead_, after about 60% of a rebuild's time).
LocalUpdate::Round LocalUpdate::triangulate_cavity() {
  if (dead_list_.size() > (local_points_.empty() ? max_dead_ : 2 * max_dead_))
    return failed("the cavity is too large");
  const size_t known = local_points_.size();
  collect_cavity_points();
  const bool retriangulated = local_points_.size() > known;
  if (retriangulated) {  // else the triangulation of the last round stands
    Stopwatch clock;
    if (known == 0) {
      if (!local_dt_.insert(local_positions_, 0)) return failed("two points coincide");
      if (!local_dt_.is_3d()) return failed("the cavity's points are flat");
      local_dt_.cells(local_);
      parts_.triangulate += clock.lap();
      local_faces_.build(local_);
      changed_.assign(local_.size(), 1);
    } else {  // a few points more: only the cells around them change
      if (!local_dt_.update(local_positions_, known, local_, placed_))
        return failed("two points coincide");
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
      if (b.kept < 0) return failed("a hull face is lost");
      kill_not_local_delaunay(b.kept);
      grown = true;
    }
  if (grown) return Round::kGrown;
  if (const Round r = fill_cavity(); r != Round::kDone) return r;
  return check_boundary();
}

// The cavity's cells over this frame's points, with their neighbors and links to the kept
// cells, spliced with the kept cells (remesh/splice.hpp).
Tetrahedralization LocalUpdate::splice() const {
  CavityCells cavity;
  const size_t n = cavity_cells_.size();
  cavity.cells.resize(n);
  cavity.refs.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const int32_t c = cavity_cells_[k];
    for (int j = 0; j < 4; ++j) {
      cavity.cells[k][j] = local_points_[local_.cells[c][j]];
      const int32_t b = face_boundary_[4 * c + j];
      DDMESH_ASSERT(b >= 0 || in_cavity_[local_.neighbors[c][j]] >= 0);
      cavity.refs[k][j] = b >= 0 ? boundary_[b].kept : -2 - in_cavity_[local_.neighbors[c][j]];
    }
  }
  std::vector<CavityLink> links;
  links.reserve(boundary_.size());
  for (const BoundaryFace& b : boundary_)
    if (b.kept >= 0) links.push_back({b.kept, b.kept_face, in_cavity_[b.inner]});
  return splice_cavity(old_, new_index_, positions_.size(), dead_, dead_list_, std::move(cavity),
                       links, threads_);
}

std::optional<Tetrahedralization> LocalUpdate::run() {
  Stopwatch clock;
  // Given up when the moved points already kill too many cells (mark_changed_cells), before
  // the inserted points' conflicts are searched, and after.
  if (!map_points() || !mark_changed_cells() || !mark_conflicts()) return std::nullopt;
  if (dead_list_.size() > max_dead_) {
    fail("the cavity is too large");
    return std::nullopt;
  }
  stats_.first_dead_cells = dead_list_.size();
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
  if (r == Round::kGrown) {
    fail("the cavity kept growing");
    return std::nullopt;
  }
  stats_.dead_cells = dead_list_.size();
  stats_.kept_cells = old_.size() - dead_list_.size();
  const double cavity = clock.lap() - parts_.triangulate;
  Tetrahedralization out = splice();
  out.parts.triangulate = parts_.triangulate;
  out.parts.cavity = cavity;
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
