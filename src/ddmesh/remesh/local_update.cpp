#include "ddmesh/remesh/local_update.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "ddmesh/error.hpp"
#include "ddmesh/remesh/canonical.hpp"
#include "ddmesh/remesh/predicates.hpp"
#include "ddmesh/stopwatch.hpp"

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

// A face between the cavity and the rest: a kept cell's (or the hull's), and the cavity's new
// cell on its other side once found.
struct BoundaryFace {
  int32_t kept;            // the old cell outside the cavity, -1 on the hull
  int8_t kept_face;        // the face's index in it
  bool inner_odd;          // the parity (face_of) with which the new cell inside sees it
  int32_t inner = -1;      // the local cell inside
  int8_t inner_face = -1;  // the face's index in it
};

class LocalUpdate {
 public:
  LocalUpdate(const std::vector<Vec3>& old_positions, const TetMesh& old_mesh,
              const std::vector<Vec3>& positions, const std::vector<int32_t>& old_index,
              const PointLocator& locator, double max_dead_share, LocalUpdateStats& stats)
      : old_positions_(old_positions),
        old_(old_mesh),
        positions_(positions),
        old_index_(old_index),
        locator_(locator),
        max_dead_(size_t(max_dead_share * double(old_mesh.size()))),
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
  int face_towards(int32_t u, int32_t c) const;

  bool map_points();
  bool mark_changed_cells();
  void kill_conflicts(int32_t start, const Vec3& p, int64_t star, int slack);
  bool mark_conflicts();
  void mark_moved_conflicts(int slack);
  Round triangulate_cavity();
  void collect_cavity_points();
  void find_boundary();
  Round fill_cavity();
  Round cover_points();
  Round check_boundary();
  void splice(Tetrahedralization& out) const;

  const std::vector<Vec3>& old_positions_;
  const TetMesh& old_;
  const std::vector<Vec3>& positions_;
  const std::vector<int32_t>& old_index_;
  const PointLocator& locator_;
  const size_t max_dead_;
  LocalUpdateStats& stats_;
  RemeshParts parts_;  // the cavity's local triangulations, summed

  std::vector<int32_t> new_index_;  // #V_old each old point's index now, -1 if removed
  std::vector<uint8_t> moved_;      // #V_old whether it moved
  std::vector<uint32_t> inserted_;  // the points without an old index
  std::vector<uint8_t> dead_;       // #C_old whether the cell is in the cavity
  std::vector<int32_t> dead_list_;  // the cavity's cells
  std::vector<uint32_t> seen_;      // #C_old the last search that saw each cell
  uint32_t stamp_ = 0;

  // The last round: the cavity's points, their triangulation, its boundary.
  std::vector<uint32_t> local_points_;  // each local vertex's index now
  std::vector<int32_t> local_of_;       // #V each point's local index, -1 if none
  TetMesh local_;
  std::vector<BoundaryFace> boundary_;
  std::unordered_map<Triple, int32_t, TripleHash> boundary_of_;  // by local vertices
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

int LocalUpdate::face_towards(int32_t u, int32_t c) const {
  const auto& n = old_.neighbors[u];
  return int(std::find(n.begin(), n.end(), c) - n.begin());
}

uint32_t LocalUpdate::apex(int32_t u, int32_t c) const { return old_.cells[u][face_towards(u, c)]; }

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
// positive, or fail the local Delaunay test across a face (both cells then).
bool LocalUpdate::mark_changed_cells() {
  for (int32_t c = 0; c < int32_t(old_.size()); ++c) {
    const Cell& t = old_.cells[c];
    bool lost = false, moved = false;
    for (uint32_t v : t) lost |= removed(v), moved |= moved_[v] != 0;
    if (!lost && !moved) continue;
    for (int i = 0; i < 4; ++i)  // the hull's points must stay where they were
      if (old_.neighbors[c][i] < 0)
        for (int j = 0; j < 4; ++j)
          if (j != i && (removed(t[j]) || moved_[t[j]])) return fail("the convex hull changed");
    if (lost || orientation(at(t[0]), at(t[1]), at(t[2]), at(t[3])) <= 0) {
      kill(c);
      continue;
    }
    for (int i = 0; i < 4; ++i) {
      const int32_t u = old_.neighbors[c][i];
      if (u < 0) continue;
      const uint32_t q = apex(u, c);
      if (!removed(q) && in_perturbed_sphere(at(t[0]), at(t[1]), at(t[2]), at(t[3]), at(q)))
        kill(c), kill(u);
    }
  }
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
  LocateCounters counters;
  for (uint32_t i : inserted_) {
    const int32_t start = locator_.locate(positions_[i], -1, counters);
    if (start < 0) return fail("an inserted point is outside the old mesh");
    kill(start);
    kill_conflicts(start, positions_[i], -1, 0);
  }
  return true;
}

// The cells in conflict with each moved vertex of the cavity, from its cells.
void LocalUpdate::mark_moved_conflicts(int slack) {
  std::vector<uint8_t> done(old_positions_.size(), 0);
  const std::vector<int32_t> cavity = dead_list_;
  for (int32_t d : cavity)
    for (uint32_t o : old_.cells[d])
      if (moved_[o] && !done[o]) {
        done[o] = 1;
        kill_conflicts(d, at(o), o, slack);
      }
}

void LocalUpdate::collect_cavity_points() {
  for (uint32_t v : local_points_) local_of_[v] = -1;
  local_points_.clear();
  auto add = [&](uint32_t v) {
    if (local_of_[v] < 0) local_of_[v] = int32_t(local_points_.size()), local_points_.push_back(v);
  };
  for (int32_t d : dead_list_)
    for (uint32_t o : old_.cells[d])
      if (!removed(o)) add(uint32_t(new_index_[o]));
  for (uint32_t i : inserted_) add(i);
}

// The cavity's boundary faces, and the local cells that have them.
void LocalUpdate::find_boundary() {
  boundary_.clear();
  boundary_of_.clear();
  const auto to_local = [&](uint32_t o) { return uint32_t(local_of_[new_index_[o]]); };
  for (int32_t d : dead_list_)
    for (int i = 0; i < 4; ++i) {
      const int32_t u = old_.neighbors[d][i];
      if (u >= 0 && dead_[u]) continue;
      BoundaryFace b{u, -1, false};
      OrientedFace f;
      if (u >= 0) {
        b.kept_face = int8_t(face_towards(u, d));
        f = face_of(old_.cells[u], b.kept_face, to_local);
        b.inner_odd = !f.odd;
      } else {
        f = face_of(old_.cells[d], i, to_local);
        b.inner_odd = f.odd;
      }
      boundary_of_.emplace(f.v, int32_t(boundary_.size()));
      boundary_.push_back(b);
    }
  face_boundary_.assign(4 * local_.size(), -1);
  for (size_t c = 0; c < local_.size(); ++c)
    for (int j = 0; j < 4; ++j) {
      const OrientedFace f = face_of(local_.cells[c], j, [](uint32_t v) { return v; });
      const auto it = boundary_of_.find(f.v);
      if (it == boundary_of_.end()) continue;
      face_boundary_[4 * c + j] = it->second;
      BoundaryFace& b = boundary_[it->second];
      if (f.odd == b.inner_odd) b.inner = int32_t(c), b.inner_face = int8_t(j);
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
  // (the old cell there) and near their old cells.
  const size_t dead = dead_list_.size();
  LocateCounters counters;
  for (size_t v = 0; v < covered.size(); ++v) {
    if (covered[v]) continue;
    const Vec3& p = positions_[local_points_[v]];
    const int32_t o = old_index_[local_points_[v]];
    if (const int32_t here = locator_.locate(p, -1, counters); here >= 0)
      kill(here), kill_conflicts(here, p, o, 3);
    if (o >= 0)
      for (int32_t d : dead_list_)
        if (std::count(old_.cells[d].begin(), old_.cells[d].end(), uint32_t(o))) {
          kill_conflicts(d, p, o, 3);
          break;
        }
  }
  if (dead_list_.size() > dead) return Round::kGrown;
  return fail("a point lies outside its cavity"), Round::kFailed;
}

// The local Delaunay test across each boundary face; a kept cell failing it joins the cavity.
LocalUpdate::Round LocalUpdate::check_boundary() {
  bool grown = false;
  for (const BoundaryFace& b : boundary_) {
    if (b.kept < 0) continue;
    const Cell& t = old_.cells[b.kept];
    const Vec3& p = positions_[local_points_[local_.cells[b.inner][b.inner_face]]];
    if (in_perturbed_sphere(at(t[0]), at(t[1]), at(t[2]), at(t[3]), p)) kill(b.kept), grown = true;
  }
  return grown ? Round::kGrown : Round::kDone;
}

LocalUpdate::Round LocalUpdate::triangulate_cavity() {
  if (dead_list_.size() > max_dead_) return fail("the cavity is too large"), Round::kFailed;
  collect_cavity_points();
  std::vector<Vec3> points;
  points.reserve(local_points_.size());
  for (uint32_t v : local_points_) points.push_back(positions_[v]);
  try {
    Tetrahedralization t = delaunay_tetrahedralize(points);
    parts_.triangulate += t.parts.total();
    if (t.kept.size() < points.size()) return fail("two points coincide"), Round::kFailed;
    local_ = std::move(t.mesh);
  } catch (const InputError&) {
    return fail("the cavity's points are flat"), Round::kFailed;
  }
  find_boundary();
  bool grown = false;
  for (const BoundaryFace& b : boundary_)
    if (b.inner < 0) {  // the face is not in the cavity's triangulation: take the cell beyond
      if (b.kept < 0) return fail("a hull face is lost"), Round::kFailed;
      kill(b.kept);
      grown = true;
    }
  if (grown) return Round::kGrown;
  if (const Round r = fill_cavity(); r != Round::kDone) return r;
  return check_boundary();
}

void LocalUpdate::splice(Tetrahedralization& out) const {
  Stopwatch clock;
  out.kept.resize(positions_.size());
  std::iota(out.kept.begin(), out.kept.end(), 0u);
  TetMesh& mesh = out.mesh;
  std::vector<int32_t> kept_id(old_.size(), -1);
  for (size_t c = 0; c < old_.size(); ++c)
    if (!dead_[c]) kept_id[c] = int32_t(mesh.cells.size()), mesh.cells.emplace_back();
  const int32_t offset = int32_t(mesh.cells.size());
  mesh.cells.resize(offset + cavity_cells_.size());
  mesh.neighbors.resize(mesh.cells.size());
  for (size_t c = 0; c < old_.size(); ++c) {
    const int32_t k = kept_id[c];
    if (k < 0) continue;
    for (int i = 0; i < 4; ++i) {
      mesh.cells[k][i] = uint32_t(new_index_[old_.cells[c][i]]);
      const int32_t u = old_.neighbors[c][i];
      mesh.neighbors[k][i] = u < 0 ? -1 : kept_id[u];  // -1 for the cavity: set below
    }
  }
  for (const BoundaryFace& b : boundary_)
    if (b.kept >= 0) mesh.neighbors[kept_id[b.kept]][b.kept_face] = offset + in_cavity_[b.inner];
  for (size_t k = 0; k < cavity_cells_.size(); ++k) {
    const int32_t c = cavity_cells_[k];
    for (int j = 0; j < 4; ++j) {
      mesh.cells[offset + k][j] = local_points_[local_.cells[c][j]];
      const int32_t b = face_boundary_[4 * c + j];
      mesh.neighbors[offset + k][j] =
          b >= 0 ? (boundary_[b].kept < 0 ? -1 : kept_id[boundary_[b].kept])
                 : offset + in_cavity_[local_.neighbors[c][j]];
    }
  }
  out.parts.splice = clock.lap();
  canonicalize(mesh, positions_.size());
  out.parts.canonical = clock.lap();
}

std::optional<Tetrahedralization> LocalUpdate::run() {
  Stopwatch clock;
  if (!map_points() || !mark_changed_cells() || !mark_conflicts()) return std::nullopt;
  if (dead_list_.size() > max_dead_) return fail("the cavity is too large"), std::nullopt;
  mark_moved_conflicts(0);
  local_of_.assign(positions_.size(), -1);
  Round r = Round::kDone;
  for (stats_.rounds = 0; !dead_list_.empty() && stats_.rounds < kMaxRounds;) {
    ++stats_.rounds;
    r = triangulate_cavity();
    if (r == Round::kFailed) return std::nullopt;
    if (r == Round::kDone) break;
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
    const PointLocator& locator, double max_dead_share, LocalUpdateStats& stats) {
  stats = LocalUpdateStats{};
  return LocalUpdate(old_positions, old_mesh, positions, old_index, locator, max_dead_share, stats)
      .run();
}

}  // namespace ddmesh
