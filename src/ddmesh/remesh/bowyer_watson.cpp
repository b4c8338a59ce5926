#include "ddmesh/remesh/bowyer_watson.hpp"

#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/core/hash_table.hpp"
#include "ddmesh/core/stopwatch.hpp"
#include "ddmesh/remesh/canonical.hpp"

namespace ddmesh {

namespace {

constexpr uint32_t kInfinite = UINT32_MAX;  // the vertex at infinity, of the cells outside the hull
constexpr uint32_t kFree = UINT32_MAX - 1;  // the first vertex of a free slot

// The hull face of a cell whose vertex k is the one at infinity, its three vertices ordered so
// that the hull's outside is on the face's positive side: the faces CGAL's
// Delaunay_triangulation_3::side_of_sphere tests.
constexpr int kHullFace[4][3] = {{2, 1, 3}, {2, 3, 0}, {1, 0, 3}, {0, 1, 2}};

// CGAL's spatial_sort (a Hilbert curve over a biased randomized insertion order, Amenta, Choi
// & Rote 2003) over point indices: the order CGAL's own insertion takes its points in.
struct IndexSortTraits {
  using Point_3 = uint32_t;
  template <double Vec3::*axis>
  struct Less {
    const Vec3* p;
    bool operator()(uint32_t a, uint32_t b) const { return p[a].*axis < p[b].*axis; }
  };
  const Vec3* p;
  Less<&Vec3::x> less_x_3_object() const { return {p}; }
  Less<&Vec3::y> less_y_3_object() const { return {p}; }
  Less<&Vec3::z> less_z_3_object() const { return {p}; }
};

class BowyerWatson {
 public:
  explicit BowyerWatson(const std::vector<Vec3>& positions) : p_(positions) {
    // A Delaunay tetrahedralization has 6.5-6.8 cells a point (random points: 6.77): room for
    // 7, so that the arrays are not copied as they grow (unused room is never resident).
    const size_t expected = positions.size() * 7 + 64;
    cells_.reserve(expected), neighbors_.reserve(expected), stamp_.reserve(expected);
  }

  // The first cell, of four points that span 3D, and the four cells outside its faces.
  void start(std::array<uint32_t, 4> v) {
    if (orientation(p_[v[0]], p_[v[1]], p_[v[2]], p_[v[3]]) < 0) std::swap(v[0], v[1]);
    const int32_t inside = new_cell(v);
    made_.clear();
    for (int i = 0; i < 4; ++i) {
      const auto& f = kOutwardFace[i];
      const int32_t z = new_cell({v[f[0]], v[f[1]], v[f[2]], kInfinite});
      neighbors_[z][3] = inside, neighbors_[inside][i] = z;
      made_.push_back(z);
    }
    link(kInfinite);
    hint_ = inside;
  }

  // Inserts point v (the Bowyer-Watson step), or merges it into the vertex at its position.
  void insert(uint32_t v) {
    const Vec3 q = p_[v];
    const int32_t first = locate(q);
    if (!infinite(first))
      for (const uint32_t w : cells_[first])
        if (p_[w] == q) return merged_.push_back({w, v});
    // The cavity: the cells in conflict with q, a connected set grown from the first over the
    // faces, and the faces of its boundary, each with the cell outside it.
    const uint32_t in = stamp_base_ += 2, out = in + 1;
    stamp_[first] = in;
    todo_.assign(1, first);
    dead_.clear(), boundary_.clear();
    while (!todo_.empty()) {
      const int32_t c = todo_.back();
      todo_.pop_back();
      dead_.push_back(c);
      for (int i = 0; i < 4; ++i) {
        const int32_t n = neighbors_[c][i];
        if (stamp_[n] == in) continue;
        if (stamp_[n] != out) {
          if (in_conflict(n, q)) {
            stamp_[n] = in, todo_.push_back(n);
            continue;
          }
          stamp_[n] = out;
        }
        std::array<uint32_t, 4> cell = cells_[c];
        cell[i] = v;  // q is on vertex i's side of the face: the new cell keeps the orientation
        boundary_.push_back({cell, n, mesh_.face_towards(n, c), i});
      }
    }
    for (const int32_t c : dead_) cells_[c][0] = kFree, free_.push_back(c);
    made_.clear();
    for (const BoundaryFace& f : boundary_) {
      const int32_t z = new_cell(f.cell);
      neighbors_[z][f.face] = f.outside, neighbors_[f.outside][f.outside_face] = z;
      made_.push_back(z);
      if (!infinite(z)) hint_ = z;
    }
    link(v);
  }

  // The finite cells, renumbered in slot order, then canonicalized; the vertices numbered in
  // the order of the kept points (the lowest index of each position).
  Tetrahedralization extract(Stopwatch& clock) {
    Tetrahedralization out;
    const size_t n = p_.size();
    std::vector<uint32_t> vertex(n);  // a point's kept index, kInfinite when merged
    std::iota(vertex.begin(), vertex.end(), 0u);
    for (const auto& [w, v] : merged_) vertex[v] = kInfinite, vertex[w] = std::min(vertex[w], v);
    for (const uint32_t k : vertex)
      if (k != kInfinite) out.kept.push_back(k);
    if (!merged_.empty()) {
      std::sort(out.kept.begin(), out.kept.end());
      std::vector<uint32_t> rank(n, kInfinite);
      for (size_t r = 0; r < out.kept.size(); ++r) rank[out.kept[r]] = uint32_t(r);
      for (uint32_t& k : vertex)
        if (k != kInfinite) k = rank[k];
    }
    // The stamps become the finite cells' new numbers; slots are read in increasing order and
    // written at a number no higher, so the arrays compact in place.
    std::vector<uint32_t>& number = stamp_;
    uint32_t m = 0;
    for (size_t s = 0; s < cells_.size(); ++s)
      number[s] = (cells_[s][0] == kFree || infinite(int32_t(s))) ? kInfinite : m++;
    for (size_t s = 0; s < cells_.size(); ++s) {
      if (number[s] == kInfinite) continue;
      const std::array<uint32_t, 4> cell = cells_[s];
      const std::array<int32_t, 4> across = neighbors_[s];
      const uint32_t r = number[s];
      for (int i = 0; i < 4; ++i) {
        cells_[r][i] = vertex[cell[i]];
        neighbors_[r][i] = number[across[i]] == kInfinite ? -1 : int32_t(number[across[i]]);
      }
    }
    cells_.resize(m), neighbors_.resize(m);
    std::vector<uint32_t>().swap(stamp_);
    out.mesh = std::move(mesh_);
    out.parts.splice = clock.lap();
    canonicalize(out.mesh, out.kept.size());
    out.parts.canonical = clock.lap();
    return out;
  }

 private:
  struct BoundaryFace {
    std::array<uint32_t, 4> cell;  // the new cell on it: the dead cell's vertices, q for one
    int32_t outside;               // the live cell across it
    int outside_face;              // the face of `outside` towards the cavity
    int face;                      // the face of the new cell towards `outside`
  };
  struct Edge {  // an entry of link()'s table
    uint64_t key;
    int32_t cell;
    int face;
  };
  static constexpr uint64_t kNoEdge = UINT64_MAX;

  bool infinite(int32_t c) const {
    const auto& v = cells_[c];
    return v[0] == kInfinite || v[1] == kInfinite || v[2] == kInfinite || v[3] == kInfinite;
  }

  int32_t new_cell(const std::array<uint32_t, 4>& v) {
    if (!free_.empty()) {
      const int32_t z = free_.back();
      free_.pop_back();
      cells_[z] = v, stamp_[z] = 0;
      return z;
    }
    cells_.push_back(v), neighbors_.push_back({-1, -1, -1, -1}), stamp_.push_back(0);
    return int32_t(cells_.size() - 1);
  }

  // Whether q lies inside the cell's circumsphere, CGAL's perturbation breaking ties; for a
  // cell outside the hull, whether q is beyond its hull face, or on the face's plane inside
  // the face's circle (CGAL's Delaunay_triangulation_3::side_of_sphere with perturb).
  bool in_conflict(int32_t c, Vec3 q) const {
    const auto& v = cells_[c];
    for (int k = 0; k < 4; ++k) {
      if (v[k] != kInfinite) continue;
      const auto& f = kHullFace[k];
      const Vec3 a = p_[v[f[0]]], b = p_[v[f[1]]], d = p_[v[f[2]]];
      if (const int o = orientation(a, b, d, q)) return o > 0;
      return in_perturbed_circle(a, b, d, q);
    }
    return in_perturbed_sphere(p_[v[0]], p_[v[1]], p_[v[2]], p_[v[3]], q);
  }

  // A cell that holds q, or one outside the hull whose hull face q lies beyond: both are in
  // conflict with q (a point of a cell other than its vertices lies inside its circumsphere).
  // The visibility walk from the last new cell, its faces tried from a random one.
  int32_t locate(Vec3 q) {
    int32_t c = hint_;
    for (size_t steps = 0;; ++steps) {
      if (steps > 4 * cells_.size() + 1000)  // a walk that cycles: predicates that disagree
        throw std::logic_error("Bowyer-Watson: the walk to a point does not end");
      const auto& v = cells_[c];
      random_ ^= random_ << 13, random_ ^= random_ >> 17, random_ ^= random_ << 5;  // xorshift32
      int32_t next = -1;
      for (uint32_t j = 0; j < 4 && next < 0; ++j) {
        const uint32_t i = (random_ + j) & 3;
        const auto& f = kOutwardFace[i];
        if (orientation(p_[v[f[0]]], p_[v[f[1]]], p_[v[f[2]]], q) > 0) next = neighbors_[c][i];
      }
      if (next < 0) return c;
      c = next;
      if (infinite(c)) return c;
    }
  }

  // Joins the cells just made around their common vertex `apex` across the faces through it:
  // the face of a cell opposite its vertex k is the face through apex and the cell's two
  // other vertices, which one other new cell has (the cavity's boundary is a closed surface).
  void link(uint32_t apex) {
    size_t size = 16;
    while (size < 4 * made_.size()) size *= 2;  // 1.5 edges a cell: at most 3/8 full
    edges_.assign(size, {kNoEdge, -1, 0});
    for (const int32_t z : made_) {
      const auto& v = cells_[z];
      for (int k = 0; k < 4; ++k) {
        if (v[k] == apex) continue;
        uint32_t lo = kInfinite, hi = 0;
        for (int m = 0; m < 4; ++m)
          if (m != k && v[m] != apex) lo = std::min(lo, v[m]), hi = std::max(hi, v[m]);
        // One multiply for the hash, not table_hash's mixing: the table is a few dozen slots
        // made anew for every point, and table_hash made the insertion 5% slower.
        const uint64_t key = uint64_t(lo) << 32 | hi;
        Edge& e = edges_[probe(
            key * 0x9E3779B97F4A7C15ull >> 40, size - 1,
            [&](size_t h) { return edges_[h].key == kNoEdge; },
            [&](size_t h) { return edges_[h].key == key; })];
        if (e.key == kNoEdge)
          e = {key, z, k};
        else
          neighbors_[z][k] = e.cell, neighbors_[e.cell][e.face] = z;
      }
    }
  }

  const std::vector<Vec3>& p_;
  // The cells (vertices; kInfinite outside the hull) and their neighbors, in slots.
  TetMesh mesh_;
  std::vector<std::array<uint32_t, 4>>& cells_ = mesh_.cells;
  std::vector<std::array<int32_t, 4>>& neighbors_ = mesh_.neighbors;
  std::vector<uint32_t> stamp_;  // stamp_base_ (+1): in (not in) the current cavity
  std::vector<int32_t> free_;    // slots of dead cells
  std::vector<std::pair<uint32_t, uint32_t>> merged_;  // (vertex, point at its position)
  uint32_t stamp_base_ = 0;
  int32_t hint_ = 0;
  uint32_t random_ = 2463534242u;
  // The current insertion's work lists.
  std::vector<int32_t> todo_, dead_, made_;
  std::vector<BoundaryFace> boundary_;
  std::vector<Edge> edges_;
};

// Four points of `order` that span 3D, the earliest there are (the first point, the first
// other, the first off their line, the first off their plane); throws InputError as
// delaunay_tetrahedralize does when there are none.
std::array<size_t, 4> first_simplex(const std::vector<Vec3>& p,
                                    const std::vector<uint32_t>& order) {
  const std::string all = "all " + std::to_string(p.size()) + " points lie in one ";
  const std::string needs = ": a tetrahedral mesh needs 4 points not in one plane";
  std::array<size_t, 4> at{0, 0, 0, 0};
  size_t i = 1;
  while (i < order.size() && p[order[i]] == p[order[0]]) ++i;
  if (i >= order.size()) throw InputError(all + "line or point" + needs);
  at[1] = i;
  while (i < order.size() && collinear(p[order[0]], p[order[at[1]]], p[order[i]])) ++i;
  at[2] = i;
  if (i >= order.size()) throw InputError(all + "line or point" + needs);
  while (i < order.size() &&
         orientation(p[order[0]], p[order[at[1]]], p[order[at[2]]], p[order[i]]) == 0)
    ++i;
  if (i >= order.size()) throw InputError(all + "plane" + needs);
  at[3] = i;
  return at;
}

}  // namespace

Tetrahedralization bowyer_watson_tetrahedralize(const std::vector<Vec3>& positions) {
  if (positions.size() < 4)
    throw InputError("a tetrahedral mesh needs at least 4 points, got " +
                     std::to_string(positions.size()));
  if (positions.size() > size_t(INT32_MAX) / 8)  // the cells are numbered in int32
    throw InputError(std::to_string(positions.size()) +
                     " points are too many for one tetrahedral mesh (at most " +
                     std::to_string(INT32_MAX / 8) + ")");
  Stopwatch clock;
  std::vector<uint32_t> order(positions.size());
  std::iota(order.begin(), order.end(), 0u);
  CGAL::spatial_sort(order.begin(), order.end(), IndexSortTraits{positions.data()});
  const std::array<size_t, 4> at = first_simplex(positions, order);
  BowyerWatson dt(positions);
  dt.start({order[at[0]], order[at[1]], order[at[2]], order[at[3]]});
  for (size_t i = 1; i < order.size(); ++i)
    if (i != at[1] && i != at[2] && i != at[3]) dt.insert(order[i]);
  std::vector<uint32_t>().swap(order);
  const double triangulate = clock.lap();
  Tetrahedralization out = dt.extract(clock);
  out.parts.triangulate = triangulate;
  return out;
}

}  // namespace ddmesh
