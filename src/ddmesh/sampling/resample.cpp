#include "ddmesh/sampling/resample.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

#include "ddmesh/core/chunked.hpp"
#include "ddmesh/core/hash_table.hpp"
#include "ddmesh/locate/relabel.hpp"
#include "ddmesh/sampling/disk_grid.hpp"

namespace ddmesh {

namespace {

// Keeps only the moved points i with keep[i].
void compact(MovedPoints& m, const std::vector<uint8_t>& keep) {
  std::vector<uint32_t> kept;
  for (size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) kept.push_back(uint32_t(i));
  m.keep_only(kept);
}

uint64_t position_key(Vec3 p) {
  uint64_t b[3];
  std::memcpy(b, &p, sizeof b);
  const uint64_t k = table_hash(b[0], b[1], b[2]);
  return k ? k : 1;  // 0 marks KeySet's empty slots
}

// A set of at most n position keys (never 0), open addressing with linear probing.
class KeySet {
 public:
  explicit KeySet(size_t n) : slots_(std::bit_ceil(2 * n + 1), 0) {}
  void insert(uint64_t k) { slots_[find(k)] = k; }
  bool contains(uint64_t k) const { return slots_[find(k)] == k; }

 private:
  size_t find(uint64_t k) const {
    return probe(
        k, slots_.size() - 1, [&](size_t s) { return slots_[s] == 0; },
        [&](size_t s) { return slots_[s] == k; });
  }
  std::vector<uint64_t> slots_;
};

constexpr uint8_t kAnyLattice = kLatticePoint | kInteriorLattice;

// A dense bit grid with cells of size r over the bounding box of some points, a cell's bit set
// when one of them lies in it or in one of its 26 neighbors. Two points closer than r have
// cells floor(x / r) at most one apart in each coordinate, so a position whose bit is clear
// has none of the points closer than r: most of the air lattice is answered by one bit
// instead of DiskGrid's 8 cells. Without points, or past kMaxBits cells
// (a box too large for its r), every position is "maybe near".
class NearMask {
 public:
  NearMask(const std::vector<Vec3>& points, double r) : r_(r) {
    if (points.empty()) return;
    Vec3 lo = points[0], hi = lo;
    for (const Vec3& p : points) lo = min(lo, p), hi = max(hi, p);
    for (int k = 0; k < 3; ++k) {
      origin_[k] = int64_t(std::floor(coordinate(lo, k) / r)) - 1;
      size_[k] = int64_t(std::floor(coordinate(hi, k) / r)) + 2 - origin_[k];
    }
    if (double(size_[0]) * double(size_[1]) * double(size_[2]) > kMaxBits) return;
    bits_.assign(size_t(size_[0] * size_[1] * size_[2] + 63) / 64, 0);
    for (const Vec3& p : points) {
      const int64_t x = cell(p, 0), y = cell(p, 1), z = cell(p, 2);
      for (int64_t a = x - 1; a <= x + 1; ++a)
        for (int64_t b = y - 1; b <= y + 1; ++b)
          for (int64_t c = z - 1; c <= z + 1; ++c) {
            const size_t i = size_t((a * size_[1] + b) * size_[2] + c);
            bits_[i / 64] |= uint64_t(1) << (i % 64);
          }
    }
    active_ = true;
  }
  bool maybe_near(Vec3 p) const {
    if (!active_) return true;
    const int64_t x = cell(p, 0), y = cell(p, 1), z = cell(p, 2);
    if (x < 0 || y < 0 || z < 0 || x >= size_[0] || y >= size_[1] || z >= size_[2]) return false;
    const size_t i = size_t((x * size_[1] + y) * size_[2] + z);
    return (bits_[i / 64] >> (i % 64)) & 1;
  }

 private:
  static constexpr double kMaxBits = double(1 << 28);  // 32 MiB
  static double coordinate(Vec3 p, int k) { return k == 0 ? p.x : k == 1 ? p.y : p.z; }
  int64_t cell(Vec3 p, int k) const {  // relative to origin_: 1 .. size_ - 2 for the points
    return int64_t(std::floor(coordinate(p, k) / r_)) - origin_[k];
  }

  double r_;
  int64_t origin_[3] = {0, 0, 0}, size_[3] = {0, 0, 0};
  std::vector<uint64_t> bits_;
  bool active_ = false;
};

// Where a new point between surface points a and b (unit normals na, nb) goes: the middle of
// the cubic through them that is tangent to their tangent planes, as PN triangles (Vlachos et
// al. 2001) curve an edge: (a + b) / 2 - ((b - a).na na + (a - b).nb nb) / 8. On a sphere it
// lies on the sphere to O(L^4); the edge's midpoint lies inside by about kappa L^2 / 8. Where
// the normals differ by more than 60 degrees (a crease, a sharp rim), the edge is taken as
// a feature line and the midpoint is kept. So it is where the two ends disagree on the bend:
// on a smooth surface both see about the same, (b - a).na ~ (a - b).nb (-L^2 / 2R on a
// sphere), while an end on a crease beside a flat face has the crease's mean normal, a slope
// the face's own end does not see; curving toward it bulged a cube's faces by 0.2 h.
Vec3 curved_midpoint(Vec3 a, Vec3 b, Vec3 na, Vec3 nb) {
  const Vec3 mid = 0.5 * (a + b);
  if (dot(na, nb) < 0.5) return mid;
  const double sa = dot(b - a, na), sb = dot(a - b, nb);
  if (std::fabs(sa - sb) > 0.5 * (std::fabs(sa) + std::fabs(sb)) + 0.05 * norm(b - a)) return mid;
  return mid - 0.125 * (sa * na + sb * nb);
}

// Floaters: the object points of the frame (below `before`, with an old index) that are on no
// surface and farther than `distance` from every kept surface point; their keep[i] is cleared.
// Returns how many.
size_t drop_floaters(const PointSet& p, size_t before, const std::vector<int32_t>& old_of,
                     const std::vector<uint32_t>& surface, double distance,
                     std::vector<uint8_t>& keep, int threads) {
  std::vector<uint8_t> is_surface(before, 0);
  for (uint32_t i : surface)
    if (i < before) is_surface[i] = 1;
  std::vector<uint32_t> loose;
  for (size_t i = 0; i < before; ++i)
    if (!is_surface[i] && old_of[i] >= 0 && !(p.flags[i] & kAnyLattice))
      loose.push_back(uint32_t(i));
  if (loose.empty()) return 0;
  DiskGrid kept_surface(distance);
  for (uint32_t i : surface)
    if (keep[i]) kept_surface.insert(p.positions[i]);
  std::vector<uint8_t> far(loose.size());
  for_each_index(loose.size(), threads,
                 [&](size_t k) { far[k] = kept_surface.free(p.positions[loose[k]]); });
  size_t dropped = 0;
  for (size_t k = 0; k < loose.size(); ++k)
    if (far[k]) keep[loose[k]] = 0, ++dropped;
  return dropped;
}

// A surface edge, with where its vertices' normals are: its surface and their indices in it.
struct SurfaceEdge {
  uint32_t a, b;             // vertex indices, a < b
  uint32_t surface, la, lb;  // the surface, and a's and b's indices in it
  bool operator==(const SurfaceEdge& o) const { return a == o.a && b == o.b; }
};

// The surface edges that `wanted(a, b)` picks (a < b, frame vertices), each once, from the
// first surface that has it (a face between two materials is in both surfaces, facing opposite
// ways), sorted by their ends; the faces are gone over on `threads` threads.
template <typename Wanted>
std::vector<SurfaceEdge> surface_edges(const std::vector<MaterialSurface>& surfaces, Wanted wanted,
                                       int threads) {
  std::vector<SurfaceEdge> edges;
  for (uint32_t k = 0; k < surfaces.size(); ++k) {
    const MaterialSurface& s = surfaces[k];
    const std::vector<SurfaceEdge> part = collect_in_order<SurfaceEdge>(
        s.faces.size(), threads, [&](size_t begin, size_t end, std::vector<SurfaceEdge>& out) {
          for (size_t f = begin; f < end; ++f)
            for (int c = 0; c < 3; ++c) {
              uint32_t la = s.faces[f][c], lb = s.faces[f][(c + 1) % 3];
              if (s.vertices[la] > s.vertices[lb]) std::swap(la, lb);
              const uint32_t a = s.vertices[la], b = s.vertices[lb];
              if (wanted(a, b)) out.push_back({a, b, k, la, lb});
            }
        });
    edges.insert(edges.end(), part.begin(), part.end());
  }
  std::sort(edges.begin(), edges.end(), [](const SurfaceEdge& x, const SurfaceEdge& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.surface < y.surface;
  });
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

}  // namespace

// A point with no other one closer than r is kept in any order: the threads find those, and
// the ordered pass goes over the others alone (it drops the same points as a pass over all of
// them, since only they can be near one another).
std::vector<uint8_t> merge_close(const std::vector<Vec3>& points, const std::vector<uint8_t>& kept,
                                 double r, int threads) {
  DiskGrid all(r), close(r);
  for (const Vec3& q : points) all.insert(q);
  std::vector<uint8_t> crowded(points.size());
  for_each_index(points.size(), threads,
                 [&](size_t k) { crowded[k] = !all.free_but(points[k], int32_t(k)); });
  std::vector<uint8_t> dropped(points.size(), 0);
  for (size_t k = 0; k < points.size(); ++k) {
    if (!crowded[k]) continue;
    if (kept[k] || close.free(points[k]))
      close.insert(points[k]);
    else
      dropped[k] = 1;
  }
  return dropped;
}

ResampleStats Resampler::apply(const Frame& frame, const std::vector<MaterialSurface>& surfaces,
                               const PointLocator& locator, MovedPoints& moved, int threads) {
  ResampleStats stats;
  if (s_.surface) resample_surface(frame, surfaces, moved, stats, threads);
  maintain_lattice(frame, locator, moved, stats, threads);
  return stats;
}

void Resampler::resample_surface(const Frame& frame, const std::vector<MaterialSurface>& surfaces,
                                 MovedPoints& moved, ResampleStats& stats, int threads) const {
  const PointSet& old = frame.points;
  std::vector<int32_t> moved_of(old.size(), -1);  // index in `moved` of each kept old point
  const std::vector<int32_t> old_of = old_indices(old, moved.points);
  for (size_t i = 0; i < old_of.size(); ++i)
    if (old_of[i] >= 0) moved_of[old_of[i]] = int32_t(i);
  std::vector<uint8_t> on_surface(old.size(), 0);
  for (const MaterialSurface& s : surfaces)
    for (uint32_t v : s.vertices) on_surface[v] = 1;

  // Split: a new point on each long edge between two moved object points, on the smooth
  // surface through them (curved_midpoint). Its previous position is the old edge's midpoint
  // moved by the same offset, so that it moves as its edge's ends do on average. A surface's
  // vertex normals are computed when one of its edges is first split.
  PointSet& p = moved.points;
  const size_t before = p.size();
  const double longest2 = s_.split_above * s_.split_above * h_ * h_;
  const auto long_edge = [&](uint32_t a, uint32_t b) {
    const int32_t i = moved_of[a], j = moved_of[b];
    if (i < 0 || j < 0 || ((p.flags[i] | p.flags[j]) & kAnyLattice)) return false;
    const Vec3 d = p.positions[i] - p.positions[j];
    return dot(d, d) > longest2;
  };
  std::vector<std::vector<Vec3>> normals(surfaces.size());
  for (const SurfaceEdge& e : surface_edges(surfaces, long_edge, threads)) {
    const int32_t i = moved_of[e.a], j = moved_of[e.b];
    Vec3 at = 0.5 * (p.positions[i] + p.positions[j]);
    if (s_.split_on_curve) {
      std::vector<Vec3>& n = normals[e.surface];
      if (n.empty()) n = vertex_normals(surfaces[e.surface], p.positions, &moved_of);
      at = curved_midpoint(p.positions[i], p.positions[j], n[e.la], n[e.lb]);
    }
    const Vec3 offset = at - 0.5 * (p.positions[i] + p.positions[j]);
    p.push_back(at, kNewId, p.object[i] >= 0 ? p.object[i] : p.object[j],
                uint8_t(p.flags[i] & p.flags[j] & kShared),
                0.5f * (p.durability[i] + p.durability[j]));
    moved.previous.push_back(0.5 * (moved.previous[i] + moved.previous[j]) + offset);
  }
  stats.inserted = p.size() - before;

  // Merge: surface points in order (the frame's, then the new midpoints), each dropped when
  // one kept before it is closer than merge_below h; refined points are kept in any case.
  std::vector<uint32_t> surface;  // the surface points in order
  for (size_t i = 0; i < p.size(); ++i)
    if (i >= before || (old_of[i] >= 0 && on_surface[old_of[i]] && !(p.flags[i] & kAnyLattice)))
      surface.push_back(uint32_t(i));
  std::vector<Vec3> at(surface.size());
  std::vector<uint8_t> refined(surface.size());
  for (size_t k = 0; k < surface.size(); ++k)
    at[k] = p.positions[surface[k]], refined[k] = p.flags[surface[k]] & kRefined;
  const std::vector<uint8_t> dropped = merge_close(at, refined, s_.merge_below * h_, threads);
  std::vector<uint8_t> keep(p.size(), 1);
  for (size_t k = 0; k < surface.size(); ++k)
    if (dropped[k]) keep[surface[k]] = 0, ++stats.merged;
  stats.floaters_removed =
      drop_floaters(p, before, old_of, surface, s_.floater_distance * h_, keep, threads);
  if (stats.merged || stats.floaters_removed) compact(moved, keep);
}

void Resampler::maintain_lattice(const Frame& frame, const PointLocator& locator,
                                 MovedPoints& moved, ResampleStats& stats, int threads) {
  if (!recorded_ && !graded_) {
    for (size_t v = 0; v < frame.points.size(); ++v)
      if (frame.points.flags[v] & kLatticePoint) lattice_home_.push_back(frame.points.positions[v]);
    recorded_ = true;
  }
  const PointSet& p = moved.points;
  DiskGrid objects(clearance_);
  std::vector<Vec3> object_points, surface_points;
  for (size_t i = 0; i < p.size(); ++i)
    if (!(p.flags[i] & kLatticePoint)) {
      objects.insert(p.positions[i]), object_points.push_back(p.positions[i]);
      if (graded_ && !(p.flags[i] & kAnyLattice)) surface_points.push_back(p.positions[i]);
    }
  const NearMask near(object_points, clearance_);
  const auto free = [&](Vec3 q) { return !near.maybe_near(q) || objects.free(q); };
  // The lattice wanted: frame 0's, or the graded one's around the object points.
  std::vector<Vec3> wanted;
  if (graded_) {
    const std::vector<uint64_t> keys = graded_->wanted(surface_points);
    wanted.resize(keys.size());
    for_each_index(keys.size(), threads, [&](size_t k) { wanted[k] = graded_->position(keys[k]); });
  }
  const std::vector<Vec3>& homes = graded_ ? wanted : lattice_home_;
  KeySet home_set(wanted.size());
  for (const Vec3& w : wanted) home_set.insert(position_key(w));
  // The present points: each stays when it is clear of the objects and (graded) wanted, the
  // tests on the threads.
  std::vector<uint32_t> lattice;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.flags[i] & kLatticePoint) lattice.push_back(uint32_t(i));
  std::vector<uint64_t> key(lattice.size());
  std::vector<uint8_t> stays(lattice.size());
  for_each_index(lattice.size(), threads, [&](size_t k) {
    const Vec3 q = p.positions[lattice[k]];
    key[k] = position_key(q);
    stays[k] = free(q) && (!graded_ || home_set.contains(key[k]));
  });
  std::vector<uint8_t> keep(p.size(), 1);
  KeySet present(lattice.size());
  for (size_t k = 0; k < lattice.size(); ++k) {
    if (stays[k]) {
      present.insert(key[k]);
    } else {
      keep[lattice[k]] = 0;
      ++stats.lattice_removed;
    }
  }
  if (stats.lattice_removed) compact(moved, keep);
  // The missing ones clear of the objects, put back where the frame has air there (labeled
  // together: a locator may know most labels without locating, as `region` does).
  const std::vector<Vec3> candidates = collect_in_order<Vec3>(
      homes.size(), threads, [&](size_t begin, size_t end, std::vector<Vec3>& out) {
        for (size_t k = begin; k < end; ++k)
          if (!present.contains(position_key(homes[k])) && free(homes[k])) out.push_back(homes[k]);
      });
  LocateCounters counters;
  const std::vector<Label> labels =
      locator.label_all(candidates, {}, frame.mesh.labels, threads, counters);
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (labels[k] != kAir) continue;  // still inside an object
    moved.points.push_back(candidates[k], kNewId, -1, kLatticePoint);
    moved.previous.push_back(candidates[k]);
    ++stats.lattice_restored;
  }
}

}  // namespace ddmesh
