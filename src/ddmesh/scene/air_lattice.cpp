#include "ddmesh/scene/air_lattice.hpp"

#include <algorithm>
#include <cmath>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/random.hpp"

namespace ddmesh {

namespace {

constexpr int64_t kMaxSteps = (int64_t(1) << 21) - 1;

// The finest level's steps along each axis: as the uniform lattice's (sample_scene). A count
// past kMaxSteps (a spacing absurdly fine for the domain) is kMaxSteps + 1, for the
// constructor to refuse and the estimate to stay finite.
std::array<int64_t, 3> finest_steps(const std::array<Vec3, 2>& box, double s) {
  std::array<int64_t, 3> n;
  for (int a = 0; a < 3; ++a) {
    const double steps = std::ceil((box[1][a] - box[0][a]) / s);
    n[a] = steps < double(kMaxSteps + 1) ? std::max<int64_t>(1, int64_t(steps)) : kMaxSteps + 1;
  }
  return n;
}

// The coarsest level: its spacing at most a quarter of the domain's longest side, so that the
// far air still has a few points a side; at most 2^10 finest steps.
int coarsest_level(const std::array<int64_t, 3>& n) {
  const int64_t longest = std::max({n[0], n[1], n[2]});
  int level = 0;
  while (level < 10 && (int64_t(4) << (level + 1)) <= longest) ++level;
  return level;
}

}  // namespace

GradedLattice::GradedLattice(const Scene& scene) : seed_(mix64(scene.seed ^ 0xa1)) {
  const auto box = scene.domain_box();
  lo_ = box[0];
  hi_ = box[1];
  jitter_ = 1e-3 * scene.lattice_spacing * scene.spacing;
  n_ = finest_steps(box, scene.lattice_spacing * scene.spacing);
  for (int a = 0; a < 3; ++a) {
    if (n_[a] > kMaxSteps)
      throw InputError(scene.name + ": the domain is more than 2^21 air lattice spacings long");
    step_[a] = (hi_[a] - lo_[a]) / double(n_[a]);
  }
  levels_ = coarsest_level(n_) + 1;
}

Vec3 GradedLattice::position(uint64_t key) const {
  const int64_t i[3] = {int64_t(key & kMaxSteps), int64_t(key >> 21 & kMaxSteps),
                        int64_t(key >> 42 & kMaxSteps)};
  // As sample_scene places the uniform lattice's points: lo + (hi - lo) i / n.
  Vec3 p;
  bool face = false;
  for (int a = 0; a < 3; ++a) {
    p[a] = lo_[a] + (hi_[a] - lo_[a]) * double(i[a]) / double(n_[a]);
    face = face || i[a] == 0 || i[a] == n_[a];
  }
  if (face) return p;
  const uint64_t h = mix64(seed_ ^ key);
  return p + jitter_ * Vec3{hash_uniform(h, 1, 0) * 2 - 1, hash_uniform(h, 2, 0) * 2 - 1,
                            hash_uniform(h, 3, 0) * 2 - 1};
}

std::vector<int64_t> GradedLattice::coarsest_axis(int a) const {
  std::vector<int64_t> out;
  const int64_t n = n_[a], step = int64_t(1) << (levels_ - 1);
  for (int64_t i = 0; i <= n; i += step) out.push_back(i);
  if (out.back() != n) out.push_back(n);  // the far face, whether or not step divides n
  return out;
}

namespace {

constexpr int64_t kOffset = 64;  // cell keys' offset, so that cells just outside stay positive

// The sorted set {c + d e_a : c in cells, d in [-kAirBand, kAirBand + 1]} of sorted cell keys
// (21 bits an axis, axis 0 lowest), without sorting: the keys alike above axis a form a
// block, and those alike from axis a up a row (its `mid`, the axis-a index); an output row
// mid' gathers the rows mid' - kAirBand - 1 .. mid' + kAirBand of its block, whose bits
// below axis a are merged (each row's are sorted).
std::vector<uint64_t> dilate(const std::vector<uint64_t>& cells, int a) {
  constexpr int64_t kBand = GradedLattice::kAirBand;
  const int shift = 21 * a;
  const uint64_t below = (uint64_t(1) << shift) - 1;
  struct Row {
    uint64_t mid;
    size_t begin, end;
  };
  std::vector<uint64_t> out;
  std::vector<Row> rows;
  std::vector<size_t> at;  // the merge's place in each gathered row
  for (size_t b = 0; b < cells.size();) {
    const uint64_t block = cells[b] >> (shift + 21);
    rows.clear();
    for (; b < cells.size() && cells[b] >> (shift + 21) == block; ++b) {
      const uint64_t mid = cells[b] >> shift & kMaxSteps;
      if (rows.empty() || rows.back().mid != mid) rows.push_back({mid, b, b});
      rows.back().end = b + 1;
    }
    const uint64_t high = shift + 21 < 64 ? block << (shift + 21) : 0;
    size_t first = 0, last = 0;  // the rows gathered for output row m: [first, last)
    for (uint64_t m = rows[0].mid - kBand;; ++m) {
      while (first < rows.size() && rows[first].mid + kBand + 1 < m) ++first;
      if (first == rows.size()) break;
      if (rows[first].mid > m + kBand) m = rows[first].mid - kBand;  // across a gap
      while (last < rows.size() && rows[last].mid <= m + kBand) ++last;
      at.clear();
      for (size_t r = first; r < last; ++r) at.push_back(rows[r].begin);
      for (;;) {  // the least bits below axis a not yet given, over the gathered rows
        uint64_t least = ~uint64_t(0);
        for (size_t r = first; r < last; ++r)
          if (at[r - first] < rows[r].end) least = std::min(least, cells[at[r - first]] & below);
        if (least == ~uint64_t(0)) break;
        out.push_back(high | m << shift | least);
        for (size_t r = first; r < last; ++r)
          if (at[r - first] < rows[r].end && (cells[at[r - first]] & below) == least)
            ++at[r - first];
      }
    }
  }
  return out;
}

}  // namespace

// The level-L cells of the object points near the domain, from their level-0 cells: floor(x /
// 2^L) = floor(floor(x) / 2^L), and x / 2^L is exact. A point farther than the band from the
// domain at level 0 (outside it) is placed at every level on its own.
std::vector<uint64_t> GradedLattice::object_cells(int level, const std::vector<uint64_t>& level0,
                                                  const std::vector<Vec3>& far) const {
  std::vector<uint64_t> cells;
  const auto add = [&](const int64_t(&c)[3]) {
    for (int a = 0; a < 3; ++a)
      if (c[a] < -(kAirBand + 1) || c[a] > (n_[a] >> level) + kAirBand + 1) return;
    cells.push_back(pack(c[0] + kOffset, c[1] + kOffset, c[2] + kOffset));
  };
  for (uint64_t k : level0) {
    const int64_t c[3] = {(int64_t(k & kMaxSteps) - kOffset) >> level,
                          (int64_t(k >> 21 & kMaxSteps) - kOffset) >> level,
                          (int64_t(k >> 42 & kMaxSteps) - kOffset) >> level};
    add(c);
  }
  const double scale = 1.0 / double(int64_t(1) << level);
  for (const Vec3& p : far) {
    int64_t c[3];
    for (int a = 0; a < 3; ++a) {
      const double t = std::floor((p[a] - lo_[a]) / step_[a] * scale);
      c[a] = int64_t(std::clamp(t, -1e15, 1e15));
    }
    add(c);
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

std::vector<uint64_t> GradedLattice::wanted(const std::vector<Vec3>& object_points) const {
  // The coarsest level everywhere, the domain's faces included (in key order).
  std::vector<uint64_t> keys;
  const int coarsest = levels_ - 1;
  const std::vector<int64_t> xs = coarsest_axis(0), ys = coarsest_axis(1), zs = coarsest_axis(2);
  for (int64_t k : zs)
    for (int64_t j : ys)
      for (int64_t i : xs) keys.push_back(pack(i, j, k));
  // Each finer level: a point m (level-L coordinates) is wanted when m - c is in
  // [-kAirBand, kAirBand + 1] on every axis for the level-L cell c of an object point, that is
  // when m is in the cells dilated by that box, done one axis at a time on sorted cell keys;
  // the points on the domain's faces are left to the coarsest level.
  std::vector<uint64_t> level0;
  std::vector<Vec3> far;
  for (const Vec3& p : object_points) {
    int64_t c[3];
    bool near = true;
    for (int a = 0; a < 3; ++a) {
      const double t = std::floor((p[a] - lo_[a]) / step_[a]);
      near = near && t >= -(kAirBand + 1) && t <= double(n_[a] + kAirBand + 1);
      c[a] = near ? int64_t(t) : 0;
    }
    const uint64_t key = pack(c[0] + kOffset, c[1] + kOffset, c[2] + kOffset);
    if (near && (level0.empty() || level0.back() != key))  // neighbors mostly share a cell
      level0.push_back(key);
    else if (!near)
      far.push_back(p);
  }
  std::sort(level0.begin(), level0.end());
  level0.erase(std::unique(level0.begin(), level0.end()), level0.end());
  std::vector<uint64_t> level_keys, merged;
  for (int level = 0; level < coarsest; ++level) {
    std::vector<uint64_t> cells = object_cells(level, level0, far);
    for (int a = 0; a < 3; ++a) cells = dilate(cells, a);
    level_keys.clear();  // in key order: the shift and the offset keep it
    for (uint64_t c : cells) {
      int64_t i[3];
      bool inner = true;
      for (int a = 0; a < 3; ++a) {
        i[a] = (int64_t(c >> (21 * a) & kMaxSteps) - kOffset) << level;
        inner = inner && i[a] > 0 && i[a] < n_[a];
      }
      if (inner) level_keys.push_back(pack(i[0], i[1], i[2]));
    }
    merged.clear();
    std::set_union(keys.begin(), keys.end(), level_keys.begin(), level_keys.end(),
                   std::back_inserter(merged));
    keys.swap(merged);
  }
  return keys;
}

double graded_lattice_points(const Scene& scene, double spacing) {
  const double s = scene.lattice_spacing * spacing;
  double area = 0;
  for (const auto& o : scene.objects) area += o.solid->area();
  const auto box = scene.domain_box();
  const auto n = finest_steps(box, s);
  const double coarse = s * double(int64_t(1) << coarsest_level(n));
  double far = 1;
  for (int a = 0; a < 3; ++a) far *= (box[1][a] - box[0][a]) / coarse + 1;
  // The band outside a surface is about kAirBand + 1/2 finest spacings thick; each coarser
  // level's band is twice as thick at an eighth of the density: 1/4 + 1/16 + ... = 1/3 more.
  return 4.0 / 3.0 * area * (GradedLattice::kAirBand + 0.5) / (s * s) + far;
}

}  // namespace ddmesh
