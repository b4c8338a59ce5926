#include "ddmesh/shapes/winding_number.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include "ddmesh/core/geometry.hpp"

namespace ddmesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

constexpr double kFourPi = 4 * std::numbers::pi;
// Leaves of the caps' tree: at most this many consecutive cap triangles.
constexpr size_t kLeafSize = 32;
// inside(): a node whose bound of |w| at p is below the first of these is only bounded; when
// the bounds leave the decision open, again with the second, then every triangle is summed.
constexpr double kFarForInside[] = {1e-2, 1e-5};
// operator(): a node whose bound is below this is replaced by its dipole, an error of at most
// twice its bound.
constexpr double kFarForValue = 5e-5;

// Sign of the orientation of the projections on the yz plane of u, v and p, p displaced by
// (e^2, e^3) in (y, z) (the symbolic perturbation of ray_crossing), 0 only when u and v
// project to the same point. Shewchuk's orient2d filter, CGAL's exact predicate behind it.
int perturbed_orientation_yz(Vec3 u, Vec3 v, Vec3 p) {
  const double left = (v.y - u.y) * (p.z - u.z), right = (v.z - u.z) * (p.y - u.y);
  const double det = left - right;
  const double bound = 3.3306690738754716e-16 * (std::fabs(left) + std::fabs(right));
  int o = det > bound ? 1 : (det < -bound ? -1 : 0);
  if (o == 0) {
    const auto exact =
        CGAL::orientation(K::Point_2(u.y, u.z), K::Point_2(v.y, v.z), K::Point_2(p.y, p.z));
    o = exact == CGAL::POSITIVE ? 1 : (exact == CGAL::NEGATIVE ? -1 : 0);
  }
  if (o != 0) return o;
  // det[v - u, q - u] with q = (p.y + e^2, p.z + e^3): its e^2 and e^3 terms, exact in doubles.
  if (u.z != v.z) return u.z > v.z ? 1 : -1;
  if (u.y != v.y) return v.y > u.y ? 1 : -1;
  return 0;
}

double squared_distance_to_box(Vec3 lo, Vec3 hi, Vec3 p) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = std::max({lo[i] - p[i], 0.0, p[i] - hi[i]});
    d2 += d * d;
  }
  return d2;
}

}  // namespace

double triangle_winding(Vec3 a, Vec3 b, Vec3 c, Vec3 p) {
  const Vec3 A = a - p, B = b - p, C = c - p;
  // det[A, B, C] = -orientation(a, b, c, p): its exact sign, perturbed on the plane.
  int s = -orientation_from_differences(A, B, C, a, b, c, p);
  if (s == 0) s = -detail::perturbation_sign(a, b, c);
  if (s == 0) return 0;  // a triangle of zero area
  double det = dot(A, cross(B, C));
  if (!(det * s > 0)) det = s * DBL_MIN;  // rounding gave the wrong sign, or 0
  const double la = norm(A), lb = norm(B), lc = norm(C);
  const double den = la * lb * lc + dot(A, B) * lc + dot(A, C) * lb + dot(B, C) * la;
  return std::atan2(det, den) / (2 * std::numbers::pi);  // omega / (4 pi), omega = 2 atan2
}

int ray_crossing(Vec3 a, Vec3 b, Vec3 c, Vec3 p) {
  const int s = perturbed_orientation_yz(a, b, p);  // the x component's sign when p is inside
  if (s == 0 || perturbed_orientation_yz(b, c, p) != s || perturbed_orientation_yz(c, a, p) != s)
    return 0;
  // The plane is ahead of p along +x when orientation(a, b, c, p) = -s; a p on the plane,
  // displaced by e along x, is beyond it.
  return orientation(a, b, c, p) == -s ? s : 0;
}

std::vector<std::vector<Triangle>> hole_caps(
    const std::vector<Vec3>& points, const std::vector<std::array<uint32_t, 3>>& triangles) {
  // Net uses of each edge, keyed by (low, high): uses low -> high minus uses high -> low.
  std::unordered_map<uint64_t, int64_t> net;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      if (a < b)
        ++net[uint64_t(a) << 32 | b];
      else
        --net[uint64_t(b) << 32 | a];
    }
  // The net boundary as directed edges u -> v (the soup's direction), with multiplicity, in
  // a deterministic order.
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  for (const auto& [key, n] : net) {
    const uint32_t lo = uint32_t(key >> 32), hi = uint32_t(key);
    for (int64_t i = 0; i < std::abs(n); ++i)
      edges.push_back(n > 0 ? std::pair{lo, hi} : std::pair{hi, lo});
  }
  std::sort(edges.begin(), edges.end());
  if (edges.empty()) return {};
  // Pieces: the connected components of the boundary's vertices (union-find).
  std::unordered_map<uint32_t, uint32_t> parent;
  auto find = [&](uint32_t v) {
    if (!parent.count(v)) parent[v] = v;
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& [u, v] : edges) {
    const uint32_t ru = find(u), rv = find(v);
    if (ru != rv) parent[std::max(ru, rv)] = std::min(ru, rv);
  }
  // Each piece's edges in the order of walks along them: from an unused edge, on from its
  // head by an unused edge leaving it while there is one.
  std::unordered_map<uint32_t, std::vector<size_t>> leaving;  // vertex -> edges from it
  for (size_t e = 0; e < edges.size(); ++e) leaving[edges[e].first].push_back(e);
  std::vector<uint8_t> used(edges.size(), 0);
  std::vector<uint32_t> roots;
  std::unordered_map<uint32_t, std::vector<size_t>> walk;  // root -> edges in walk order
  for (size_t start = 0; start < edges.size(); ++start) {
    if (used[start]) continue;
    const uint32_t root = find(edges[start].first);
    if (!walk.count(root)) roots.push_back(root);
    auto& order = walk[root];
    for (size_t e = start; !used[e];) {
      used[e] = 1;
      order.push_back(e);
      const auto& next = leaving[edges[e].second];
      const auto it = std::find_if(next.begin(), next.end(), [&](size_t f) { return !used[f]; });
      if (it == next.end()) break;
      e = *it;
    }
  }
  std::vector<std::vector<Triangle>> caps;
  for (uint32_t root : roots) {
    const auto& order = walk[root];
    std::vector<uint32_t> vertices;
    for (size_t e : order) vertices.push_back(edges[e].first), vertices.push_back(edges[e].second);
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    Vec3 centroid;
    for (uint32_t v : vertices) centroid += points[v];
    centroid = centroid / double(vertices.size());
    auto& cap = caps.emplace_back();
    for (size_t e : order)
      cap.push_back({centroid, points[edges[e].second], points[edges[e].first]});
  }
  return caps;
}

WindingNumber::WindingNumber(const std::vector<Triangle>& triangles,
                             const std::vector<std::vector<Triangle>>& caps) {
  auto add = [&](const Triangle& t) {
    const auto [a, b, c] = t;
    entries_.push_back({std::min({a.y, b.y, c.y}), std::max({a.y, b.y, c.y}),
                        std::min({a.z, b.z, c.z}), std::max({a.z, b.z, c.z}),
                        std::max({a.x, b.x, c.x}), a, b, c});
  };
  for (const Triangle& t : triangles) add(t);
  // The leaves: runs of consecutive triangles of a cap (near each other along its walk).
  std::vector<Node> leaves;
  for (const auto& cap : caps)
    for (size_t begin = 0; begin < cap.size(); begin += kLeafSize) {
      Node leaf;
      leaf.begin = uint32_t(caps_.size());
      leaf.lo = leaf.hi = cap[begin][0];
      Vec3 weighted;
      for (size_t i = begin; i < std::min(cap.size(), begin + kLeafSize); ++i) {
        const auto& [a, b, c] = cap[i];
        add(cap[i]);
        caps_.push_back(cap[i]);
        for (const Vec3& v : cap[i]) leaf.lo = min(leaf.lo, v), leaf.hi = max(leaf.hi, v);
        const Vec3 n = 0.5 * cross(b - a, c - a);
        leaf.area_vector += n;
        leaf.area += norm(n);
        weighted += (norm(n) / 3) * (a + b + c);
      }
      leaf.end = uint32_t(caps_.size());
      leaf.centroid = leaf.area > 0 ? weighted / leaf.area : 0.5 * (leaf.lo + leaf.hi);
      leaves.push_back(leaf);
    }
  if (!leaves.empty()) build_tree(leaves, 0, leaves.size());
  if (entries_.empty()) return;
  // The grid over the yz box of every triangle, about one grid cell per triangle.
  double y1 = entries_[0].y_max, z1 = entries_[0].z_max;
  y0_ = entries_[0].y_min, z0_ = entries_[0].z_min;
  for (const Entry& e : entries_) {
    y0_ = std::min(y0_, e.y_min), y1 = std::max(y1, e.y_max);
    z0_ = std::min(z0_, e.z_min), z1 = std::max(z1, e.z_max);
  }
  const double extent = std::max(y1 - y0_, z1 - z0_);
  double side = std::sqrt((y1 - y0_) * (z1 - z0_) / double(entries_.size()));
  if (!(side > extent / 4096)) side = extent > 0 ? extent / 4096 : 1.0;
  inverse_cell_ = 1 / side;
  ny_ = std::max<int64_t>(1, int64_t(std::ceil((y1 - y0_) * inverse_cell_)));
  nz_ = std::max<int64_t>(1, int64_t(std::ceil((z1 - z0_) * inverse_cell_)));
  // Cell coordinates are monotone in y and z, so a p in a triangle's closed yz box is in one
  // of the grid cells the box's corners span.
  cell_start_.assign(size_t(ny_ * nz_ + 1), 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<uint32_t> fill;
    if (pass == 1) {
      std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
      cell_entries_.resize(cell_start_.back());
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (uint32_t i = 0; i < entries_.size(); ++i) {
      const Entry& e = entries_[i];
      for (int64_t iy = cell(e.y_min, y0_, ny_); iy <= cell(e.y_max, y0_, ny_); ++iy)
        for (int64_t iz = cell(e.z_min, z0_, nz_); iz <= cell(e.z_max, z0_, nz_); ++iz) {
          const size_t g = size_t(iy * nz_ + iz);
          if (pass == 0)
            ++cell_start_[g + 1];
          else
            cell_entries_[fill[g]++] = i;
        }
    }
  }
}

int WindingNumber::crossings(Vec3 p) const {
  if (entries_.empty()) return 0;
  const size_t g = size_t(cell(p.y, y0_, ny_) * nz_ + cell(p.z, z0_, nz_));
  int w = 0;
  for (uint32_t k = cell_start_[g]; k < cell_start_[g + 1]; ++k) {
    const Entry& e = entries_[cell_entries_[k]];
    // Not crossed: behind p, or p + (e, e^2, e^3) outside the triangle's yz box.
    if (e.x_max < p.x || p.y < e.y_min || p.y >= e.y_max || p.z < e.z_min || p.z >= e.z_max)
      continue;
    w += ray_crossing(e.a, e.b, e.c, p);
  }
  return w;
}

uint32_t WindingNumber::build_tree(std::vector<Node>& leaves, size_t begin, size_t end) {
  const uint32_t index = uint32_t(nodes_.size());
  if (end - begin == 1) {
    nodes_.push_back(leaves[begin]);
    return index;
  }
  nodes_.emplace_back();
  Vec3 lo = leaves[begin].centroid, hi = lo;
  for (size_t i = begin; i < end; ++i)
    lo = min(lo, leaves[i].centroid), hi = max(hi, leaves[i].centroid);
  const Vec3 size = hi - lo;
  const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
  const size_t middle = (begin + end) / 2;
  std::nth_element(
      leaves.begin() + begin, leaves.begin() + middle, leaves.begin() + end,
      [axis](const Node& a, const Node& b) { return a.centroid[axis] < b.centroid[axis]; });
  const uint32_t left = build_tree(leaves, begin, middle), right = build_tree(leaves, middle, end);
  Node& n = nodes_[index];
  const Node &l = nodes_[left], &r = nodes_[right];
  n.lo = min(l.lo, r.lo), n.hi = max(l.hi, r.hi);
  n.area = l.area + r.area;
  n.area_vector = l.area_vector + r.area_vector;
  n.centroid =
      n.area > 0 ? (l.area * l.centroid + r.area * r.centroid) / n.area : 0.5 * (n.lo + n.hi);
  n.left = left, n.right = right;
  return index;
}

int64_t WindingNumber::cell(double v, double v0, int64_t n) const {
  return int64_t(std::clamp((v - v0) * inverse_cell_, 0.0, double(n - 1)));
}

double WindingNumber::bound(const Node& n, Vec3 p) {
  const double d2 = squared_distance_to_box(n.lo, n.hi, p);
  return d2 > 0 ? n.area / (kFourPi * d2) : INFINITY;
}

double WindingNumber::leaf_winding(const Node& n, Vec3 p) const {
  double w = 0;
  for (uint32_t i = n.begin; i < n.end; ++i)
    w += triangle_winding(caps_[i][0], caps_[i][1], caps_[i][2], p);
  return w;
}

double WindingNumber::caps_winding(Vec3 p, double far, double& slack) const {
  double near = 0;
  slack = 0;
  uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    const double b = bound(n, p);
    if (b < far)
      slack += b;
    else if (n.left == 0)  // a leaf (the root is no node's child)
      near += leaf_winding(n, p);
    else
      stack[top++] = n.left, stack[top++] = n.right;
  }
  return near;
}

double WindingNumber::operator()(Vec3 p) const {
  double w = crossings(p);
  if (nodes_.empty()) return w;
  uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (bound(n, p) < kFarForValue) {
      const Vec3 r = n.centroid - p;
      const double d = norm(r);
      w -= dot(n.area_vector, r) / (kFourPi * d * d * d);  // Barill et al.'s dipole term
    } else if (n.left == 0) {
      w -= leaf_winding(n, p);
    } else {
      stack[top++] = n.left, stack[top++] = n.right;
    }
  }
  return w;
}

bool WindingNumber::inside(Vec3 p) const {
  const int k = crossings(p);
  if (nodes_.empty()) return k >= 1;
  // w = k - w_C > 1/2 exactly when w_C < k - 1/2; w_C is within slack of near.
  const double target = k - 0.5;
  for (double far : kFarForInside) {
    double slack = 0;
    const double near = caps_winding(p, far, slack);
    if (near + slack < target) return true;
    if (near - slack >= target) return false;
  }
  double slack = 0;
  return caps_winding(p, 0, slack) < target;
}

}  // namespace ddmesh
