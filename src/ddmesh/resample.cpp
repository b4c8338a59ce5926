#include "ddmesh/resample.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

#include "ddmesh/disk_grid.hpp"
#include "ddmesh/relabel.hpp"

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
  const uint64_t k = mix64(mix64(mix64(b[0]) ^ b[1]) ^ b[2]);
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
    const size_t mask = slots_.size() - 1;
    size_t s = k & mask;
    while (slots_[s] != 0 && slots_[s] != k) s = (s + 1) & mask;
    return s;
  }
  std::vector<uint64_t> slots_;
};

constexpr uint8_t kAnyLattice = kLatticePoint | kInteriorLattice;

}  // namespace

ResampleStats Resampler::apply(const Frame& frame, const std::vector<MaterialSurface>& surfaces,
                               const PointLocator& locator, MovedPoints& moved) {
  ResampleStats stats;
  if (s_.surface) resample_surface(frame, surfaces, moved, stats);
  maintain_lattice(frame, locator, moved, stats);
  return stats;
}

void Resampler::resample_surface(const Frame& frame, const std::vector<MaterialSurface>& surfaces,
                                 MovedPoints& moved, ResampleStats& stats) const {
  const PointSet& old = frame.points;
  std::vector<int32_t> moved_of(old.size(), -1);  // index in `moved` of each kept old point
  const std::vector<int32_t> old_of = old_indices(old, moved.points);
  for (size_t i = 0; i < old_of.size(); ++i)
    if (old_of[i] >= 0) moved_of[old_of[i]] = int32_t(i);
  std::vector<uint8_t> on_surface(old.size(), 0);
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  for (const MaterialSurface& s : surfaces)
    for (const auto& f : s.faces)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = s.vertices[f[k]], b = s.vertices[f[(k + 1) % 3]];
        on_surface[a] = 1;
        edges.emplace_back(std::min(a, b), std::max(a, b));
      }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  // Split: the midpoint of each long edge between two moved object points.
  PointSet& p = moved.points;
  const size_t before = p.size();
  for (const auto& [a, b] : edges) {
    const int32_t i = moved_of[a], j = moved_of[b];
    if (i < 0 || j < 0 || ((p.flags[i] | p.flags[j]) & kAnyLattice)) continue;
    const Vec3 d = p.positions[i] - p.positions[j];
    if (dot(d, d) <= s_.split_above * s_.split_above * h_ * h_) continue;
    p.push_back(0.5 * (p.positions[i] + p.positions[j]), kNewId,
                p.object[i] >= 0 ? p.object[i] : p.object[j],
                uint8_t(p.flags[i] & p.flags[j] & kShared),
                0.5f * (p.durability[i] + p.durability[j]));
    moved.previous.push_back(0.5 * (moved.previous[i] + moved.previous[j]));
  }
  stats.inserted = p.size() - before;

  // Merge: surface points in order (the frame's, then the new midpoints), each dropped when
  // one kept before it is closer than merge_below h; refined points are kept in any case.
  std::vector<uint8_t> keep(p.size(), 1), surface_point(p.size(), 0);
  for (size_t i = 0; i < p.size(); ++i)
    surface_point[i] =
        i >= before || (old_of[i] >= 0 && on_surface[old_of[i]] && !(p.flags[i] & kAnyLattice));
  DiskGrid close(s_.merge_below * h_), kept_surface(s_.floater_distance * h_);
  for (size_t i = 0; i < p.size(); ++i) {
    if (!surface_point[i]) continue;
    if ((p.flags[i] & kRefined) || close.free(p.positions[i])) {
      close.insert(p.positions[i]);
      kept_surface.insert(p.positions[i]);
    } else {
      keep[i] = 0;
      ++stats.merged;
    }
  }
  // Floaters: object points of the frame that are on no surface and far from all of them.
  for (size_t i = 0; i < before; ++i)
    if (!surface_point[i] && old_of[i] >= 0 && !(p.flags[i] & kAnyLattice) &&
        kept_surface.free(p.positions[i])) {
      keep[i] = 0;
      ++stats.floaters_removed;
    }
  if (stats.merged || stats.floaters_removed) compact(moved, keep);
}

void Resampler::maintain_lattice(const Frame& frame, const PointLocator& locator,
                                 MovedPoints& moved, ResampleStats& stats) {
  if (!recorded_) {
    for (size_t v = 0; v < frame.points.size(); ++v)
      if (frame.points.flags[v] & kLatticePoint) lattice_home_.push_back(frame.points.positions[v]);
    recorded_ = true;
  }
  const PointSet& p = moved.points;
  DiskGrid objects(clearance_);
  for (size_t i = 0; i < p.size(); ++i)
    if (!(p.flags[i] & kLatticePoint)) objects.insert(p.positions[i]);
  std::vector<uint8_t> keep(p.size(), 1);
  KeySet present(size_t(
      std::count_if(p.flags.begin(), p.flags.end(), [](uint8_t f) { return f & kLatticePoint; })));
  for (size_t i = 0; i < p.size(); ++i)
    if (p.flags[i] & kLatticePoint) {
      present.insert(position_key(p.positions[i]));
      if (!objects.free(p.positions[i])) {
        keep[i] = 0;
        ++stats.lattice_removed;
      }
    }
  if (stats.lattice_removed) compact(moved, keep);
  LocateCounters counters;
  for (const Vec3& home : lattice_home_) {
    if (present.contains(position_key(home)) || !objects.free(home)) continue;
    const int32_t cell = locator.locate(home, -1, counters);
    if (cell >= 0 && frame.mesh.labels[cell] != kAir) continue;  // still inside an object
    moved.points.push_back(home, kNewId, -1, kLatticePoint);
    moved.previous.push_back(home);
    ++stats.lattice_restored;
  }
}

}  // namespace ddmesh
