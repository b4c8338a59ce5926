#include "ddmesh/shapes/mesh_solid.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include "ddmesh/core/error.hpp"
#include "ddmesh/io/mesh_file.hpp"
#include "ddmesh/shapes/winding_number.hpp"

namespace ddmesh {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Triangles = std::vector<K::Triangle_3>;
using TriangleTree = CGAL::AABB_tree<
    CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>>>;

Vec3 vec(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }
K::Point_3 point(Vec3 p) { return {p.x, p.y, p.z}; }

// Where polygons whose edges are each shared by at most two faces still do not make a
// manifold: a directed edge that two faces both use (their orientations disagree), else a
// vertex whose faces form more than one fan (faces around it joined across their edges at
// it); "" when there is neither.
std::string flipped_or_pinched(const std::vector<std::vector<size_t>>& polygons) {
  std::map<std::pair<size_t, size_t>, size_t> directed;  // edge a -> b: the face using it
  std::map<size_t, std::vector<std::pair<size_t, size_t>>> around;  // v -> (face, neighbor)
  for (size_t f = 0; f < polygons.size(); ++f)
    for (size_t k = 0, n = polygons[f].size(); k < n; ++k) {
      const size_t a = polygons[f][k], b = polygons[f][(k + 1) % n];
      const auto [it, fresh] = directed.emplace(std::pair{a, b}, f);
      if (!fresh)
        return "faces " + std::to_string(it->second) + " and " + std::to_string(f) +
               " are oriented inconsistently across edge (" + std::to_string(a) + ", " +
               std::to_string(b) + ")";
      around[a].push_back({f, b});
      around[b].push_back({f, a});
    }
  for (const auto& [v, faces] : around) {
    // Faces at v, joined when they share an edge (v, w): one fan is one group.
    std::map<size_t, size_t> parent;
    const auto find = [&](size_t f) {
      while (parent[f] != f) f = parent[f] = parent[parent[f]];
      return f;
    };
    std::map<size_t, size_t> first_with;  // w -> a face with edge (v, w)
    for (const auto& [f, w] : faces) parent.emplace(f, f);
    for (const auto& [f, w] : faces)
      if (const auto [it, fresh] = first_with.emplace(w, f); !fresh)
        parent[find(f)] = find(it->second);
    std::set<size_t> fans;
    for (const auto& [f, w] : faces) fans.insert(find(f));
    if (fans.size() > 1)
      return "vertex " + std::to_string(v) + " joins " + std::to_string(fans.size()) +
             " separate fans of faces";
  }
  return "";
}

// How the polygons share edges: `open` names an edge used by one face (a hole), `nonmanifold`
// an edge shared by more than two faces, or a vertex joining separate fans, or faces oriented
// inconsistently; each "" when there is none. Sets r.closed and r.manifold.
struct Topology {
  std::string open, nonmanifold;
};
Topology check_closed_and_manifold(const std::vector<std::vector<size_t>>& polygons,
                                   MeshReport& r) {
  std::map<std::pair<size_t, size_t>, std::pair<int, size_t>> uses;  // edge -> (count, a face)
  for (size_t f = 0; f < polygons.size(); ++f)
    for (size_t k = 0; k < polygons[f].size(); ++k) {
      size_t a = polygons[f][k], b = polygons[f][(k + 1) % polygons[f].size()];
      if (a > b) std::swap(a, b);
      auto& u = uses[{a, b}];
      ++u.first;
      u.second = f;
    }
  Topology t;
  for (const auto& [e, u] : uses) {
    const std::string name = "edge (" + std::to_string(e.first) + ", " + std::to_string(e.second) +
                             ") of face " + std::to_string(u.second);
    if (u.first == 1 && t.open.empty()) t.open = name;
    if (u.first > 2 && t.nonmanifold.empty())
      t.nonmanifold = name + " is shared by " + std::to_string(u.first) + " faces";
  }
  if (t.nonmanifold.empty() && !PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    t.nonmanifold = flipped_or_pinched(polygons);
    if (t.nonmanifold.empty())  // CGAL's test finds what ours does not: say what it checks
      t.nonmanifold = "a vertex joins separate fans of faces, or faces are oriented inconsistently";
  }
  r.closed = t.open.empty();
  r.manifold = t.nonmanifold.empty();
  return t;
}

// What the strict rules refuse in the topology (the first of non-manifold, then open), or "".
std::string strict_problem(const Topology& t) {
  if (!t.nonmanifold.empty()) return "not manifold: " + t.nonmanifold;
  if (!t.open.empty()) return "not closed: " + t.open + " has no neighbor";
  return "";
}

// The polygons with a vertex more than once (such as 0 1 2 1) as the fans of triangles from
// their first vertex that have three different ones: the same chain of edges, so the same
// winding number, and polygons CGAL's orientation of soups can take.
void split_polygons_with_repeated_vertices(PolygonSoup& soup) {
  std::vector<std::vector<size_t>> polygons;
  for (auto& polygon : soup.polygons) {
    std::vector<size_t> sorted = polygon;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end()) {
      polygons.push_back(std::move(polygon));
      continue;
    }
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      const size_t a = polygon[0], b = polygon[k], c = polygon[k + 1];
      if (a != b && b != c && c != a) polygons.push_back({a, b, c});
    }
  }
  soup.polygons = std::move(polygons);
}

// The soup as a triangle mesh, into `mesh`: polygons triangulated, points of no polygon left
// out; a soup that is not a polygon mesh first oriented consistently where it can be (CGAL's
// orient_polygon_soup, which duplicates points where the soup is not a manifold). Returns ""
// or what went wrong.
std::string triangulated_mesh(const PolygonSoup& soup, Mesh& mesh) {
  std::vector<K::Point_3> points;
  for (const Vec3& p : soup.points) points.push_back(point(p));
  std::vector<std::vector<size_t>> polygons = soup.polygons;
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) PMP::orient_polygon_soup(points, polygons);
  mesh.clear();
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  PMP::remove_isolated_vertices(mesh);
  mesh.collect_garbage();
  PMP::triangulate_faces(mesh);
  if (!CGAL::is_triangle_mesh(mesh)) return "a polygon cannot be triangulated";
  return "";
}

// Sets r.components of a triangle mesh and each face's component in `component`.
void measure_components(Mesh& mesh, MeshReport& r, std::vector<size_t>& component) {
  auto property = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:component", 0).first;
  r.components = PMP::connected_components(mesh, property);
  component.clear();
  for (auto f : mesh.faces()) component.push_back(property[f]);
  mesh.remove_property_map(property);
}

// The edges (end points) of a triangle mesh shared by two faces whose normals make an angle of
// more than kSharpAngleDeg.
std::vector<std::pair<Vec3, Vec3>> sharp_edges(const Mesh& mesh) {
  const double cos_sharp = std::cos(kSharpAngleDeg * std::numbers::pi / 180);
  std::vector<std::pair<Vec3, Vec3>> sharp;
  for (auto e : mesh.edges()) {
    if (mesh.is_border(e)) continue;
    const auto h = mesh.halfedge(e);
    const K::Vector_3 n1 = PMP::compute_face_normal(mesh.face(h), mesh);
    const K::Vector_3 n2 = PMP::compute_face_normal(mesh.face(mesh.opposite(h)), mesh);
    if (n1 * n2 < cos_sharp)
      sharp.push_back({vec(mesh.point(mesh.source(h))), vec(mesh.point(mesh.target(h)))});
  }
  return sharp;
}

using IndexTriangle = std::array<uint32_t, 3>;

// Six times the signed volume of the closed chain of the triangles and caps (about o).
double six_volume(const std::vector<Vec3>& points, const std::vector<IndexTriangle>& triangles,
                  const std::vector<std::vector<Triangle>>& caps, Vec3 o) {
  double v = 0;
  for (const auto& [a, b, c] : triangles)
    v += dot(points[a] - o, cross(points[b] - o, points[c] - o));
  for (const auto& cap : caps)
    for (const auto& [a, b, c] : cap) v += dot(a - o, cross(b - o, c - o));
  return v;
}

// What the solid is made of: the oriented faces, the caps of their holes, the sharp edges.
struct MeshParts {
  std::vector<Triangle> faces;
  std::vector<std::vector<Triangle>> caps;
  std::vector<std::pair<Vec3, Vec3>> sharp;
};

std::string point_text(Vec3 p) {
  char text[100];
  std::snprintf(text, sizeof text, "(%.4g, %.4g, %.4g)", p.x, p.y, p.z);
  return text;
}

std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g%%", 100 * share);
  return text;
}

// Sets r.ambiguous_share, and in `where` the centroid of the ambiguous grid points, if any: the
// winding number at the centers of a 48^3 grid over the bounding box grown by a quarter of its
// largest side each way (the values near 1/2 across a hole reach out of the box). Returns the
// number of grid points inside (w > 1/2).
size_t measure_ambiguity(const WindingNumber& w, MeshReport& r, Vec3& where) {
  constexpr int n = 48;
  const Vec3 size = r.hi - r.lo;
  const double grow = 0.25 * std::max({size.x, size.y, size.z});
  const Vec3 lo = r.lo - Vec3{grow, grow, grow},
             step = (size + Vec3{2 * grow, 2 * grow, 2 * grow}) / n;
  size_t inside = 0, ambiguous = 0;
  Vec3 sum;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 p{lo.x + (i + 0.5) * step.x, lo.y + (j + 0.5) * step.y,
                     lo.z + (k + 0.5) * step.z};
        const double value = w(p);
        inside += value > 0.5;
        if (value >= 0.3 && value <= 0.7) ++ambiguous, sum += p;
      }
  r.ambiguous_share = inside ? double(ambiguous) / double(inside) : 0.0;
  if (ambiguous) where = sum / double(ambiguous);
  return inside;
}

// Scales the soup's points about the center of their box, its largest side to `size`.
void fit_to_size(PolygonSoup& soup, double size) {
  Vec3 lo = soup.points[soup.polygons[0][0]], hi = lo;
  for (const auto& polygon : soup.polygons)
    for (size_t v : polygon) lo = min(lo, soup.points[v]), hi = max(hi, soup.points[v]);
  const Vec3 center = 0.5 * (lo + hi), box = hi - lo;
  const double s = size / std::max({box.x, box.y, box.z});
  for (Vec3& p : soup.points) p = s * (p - center);
}

// The mesh's faces over its distinct points (the mesh's duplicates of a point are that point).
void indexed_triangles(const Mesh& mesh, std::vector<Vec3>& points,
                       std::vector<IndexTriangle>& triangles) {
  std::map<std::tuple<double, double, double>, uint32_t> index;
  std::vector<uint32_t> vertex_index(mesh.number_of_vertices());
  for (auto v : mesh.vertices()) {
    const Vec3 p = vec(mesh.point(v));
    const auto [it, inserted] = index.emplace(std::tuple{p.x, p.y, p.z}, uint32_t(points.size()));
    if (inserted) points.push_back(p);
    vertex_index[size_t(v)] = it->second;
  }
  for (auto f : mesh.faces()) {
    const auto h = mesh.halfedge(f);
    triangles.push_back({vertex_index[size_t(mesh.source(h))], vertex_index[size_t(mesh.target(h))],
                         vertex_index[size_t(mesh.target(mesh.next(h)))]});
  }
}

// Turns each component outward by the sign of its volume, its holes closed by their caps.
void orient_components(const std::vector<Vec3>& points, const std::vector<size_t>& component,
                       size_t components, Vec3 middle, std::vector<IndexTriangle>& triangles) {
  std::vector<std::vector<IndexTriangle>> parts(components);
  for (size_t f = 0; f < triangles.size(); ++f) parts[component[f]].push_back(triangles[f]);
  std::vector<uint8_t> flip(components);
  for (size_t c = 0; c < parts.size(); ++c)
    flip[c] = six_volume(points, parts[c], hole_caps(points, parts[c]), middle) < 0;
  for (size_t f = 0; f < triangles.size(); ++f)
    if (flip[component[f]]) std::swap(triangles[f][1], triangles[f][2]);
}

// A mesh with holes: why its winding number cannot tell its inside, or "" and a warning in r.
std::string check_holes(const std::vector<Triangle>& faces,
                        const std::vector<std::vector<Triangle>>& caps, const Topology& topology,
                        MeshReport& r) {
  const WindingNumber w(faces, caps);
  Vec3 where = caps[0][0][0];  // the first cap's apex
  const size_t inside = measure_ambiguity(w, r, where);
  const std::string edge = topology.open.empty()
                               ? "its faces use edges more often one way than the other"
                               : topology.open + " has no neighbor";
  const std::string hole = "not closed: " + edge + " (" + std::to_string(r.boundary_edges) +
                           " boundary edges in " + std::to_string(r.holes) +
                           (r.holes == 1 ? " hole)" : " holes)");
  if (inside == 0) return hole + ", and its winding number exceeds 1/2 nowhere";
  if (r.ambiguous_share > kMaxAmbiguousShare)
    return hole +
           ", and a hole is too large for its winding number to tell inside from "
           "outside: " +
           percent(r.ambiguous_share) +
           " of the solid has a winding number between 0.3 and 0.7 (ddmesh accepts "
           "at most " +
           percent(kMaxAmbiguousShare) + "), around " + point_text(where);
  r.warnings.push_back(hole + "; inside is where its winding number exceeds 1/2, which leaves " +
                       percent(r.ambiguous_share) + " of the solid between 0.3 and 0.7, around " +
                       point_text(where));
  return "";
}

// The warnings of an accepted mesh's other defects: not manifold, self-intersecting or
// overlapping, repeated points merged.
void add_defect_warnings(const Topology& topology,
                         const std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>>& pairs,
                         size_t merged, MeshReport& r) {
  if (!r.manifold)
    r.warnings.push_back("not manifold: " + topology.nonmanifold +
                         "; inside is where its winding number exceeds 1/2");
  if (r.self_intersections) {
    const auto& [f, g] = pairs[0];
    const std::string first = "faces " + std::to_string(size_t(f)) + " and " +
                              std::to_string(size_t(g)) + " intersect (" +
                              std::to_string(pairs.size()) + " pairs in all";
    if (r.overlaps == r.self_intersections)
      r.warnings.push_back("overlapping parts: " + first + ", between " +
                           std::to_string(r.components) +
                           " components); the solid is their union, where the winding number "
                           "exceeds 1/2");
    else
      r.warnings.push_back("self-intersecting: " + first +
                           "); the solid is where its winding number exceeds 1/2, the union of "
                           "its parts");
  }
  if (merged)
    r.warnings.push_back(std::to_string(merged) +
                         " vertices repeat the coordinates of another, and are taken as it");
}

// Reads the file and checks it (the report); with `out`, builds what the solid is made of when
// the mesh is acceptable. `fit` scales the mesh first (make_mesh_solid).
MeshReport read_and_check(const std::string& path, const MeshRules& rules,
                          std::optional<double> fit, MeshParts* out) {
  MeshReport r;
  auto fail = [&](const std::string& why) {
    r.problem = path + ": " + why;
    r.warnings.clear();
    return r;
  };
  PolygonSoup soup;
  if (const std::string why = read_polygon_soup(path, soup); !why.empty()) return fail(why);
  r.vertices = soup.points.size();
  if (fit) fit_to_size(soup, *fit);
  // Strict: the soup as it is must be a closed manifold. Else defects are warnings.
  Topology topology = check_closed_and_manifold(soup.polygons, r);
  if (rules.strict && !strict_problem(topology).empty()) return fail(strict_problem(topology));
  // Not closed as it is: its points may repeat (as STL files, and OBJ files split at texture
  // seams, repeat them); coincident points are then made one.
  const size_t merged = r.closed ? 0 : merge_coincident_points(soup);
  if (!rules.strict) split_polygons_with_repeated_vertices(soup);
  if (soup.polygons.empty()) return fail("the mesh is empty (every face is degenerate)");
  if (!rules.strict) topology = check_closed_and_manifold(soup.polygons, r);
  Mesh mesh;
  if (const std::string why = triangulated_mesh(soup, mesh); !why.empty()) return fail(why);
  r.faces = mesh.number_of_faces();
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  r.self_intersections = pairs.size();
  std::vector<size_t> component;
  measure_components(mesh, r, component);
  for (const auto& [f, g] : pairs) r.overlaps += component[f] != component[g];
  if (r.self_intersections && rules.strict && !rules.allow_self_intersections)
    return fail("self-intersecting: faces " + std::to_string(size_t(pairs[0].first)) + " and " +
                std::to_string(size_t(pairs[0].second)) + " intersect (" +
                std::to_string(pairs.size()) + " pairs in all)");
  const bool sound = r.closed && r.manifold && pairs.empty();
  if (sound) PMP::orient_to_bound_a_volume(mesh);
  std::vector<std::pair<Vec3, Vec3>> sharp = sharp_edges(mesh);
  r.sharp_edges = sharp.size();

  std::vector<Vec3> points;
  std::vector<IndexTriangle> triangles;
  indexed_triangles(mesh, points, triangles);
  r.lo = r.hi = points[0];
  for (const Vec3& p : points) r.lo = min(r.lo, p), r.hi = max(r.hi, p);
  const Vec3 middle = 0.5 * (r.lo + r.hi);
  if (!sound) orient_components(points, component, r.components, middle, triangles);
  const std::vector<std::vector<Triangle>> caps = hole_caps(points, triangles);
  r.holes = caps.size();
  for (const auto& cap : caps) r.boundary_edges += cap.size();
  r.volume = six_volume(points, triangles, caps, middle) / 6;
  r.measured = true;
  for (const auto& [a, b, c] : triangles)
    r.area += 0.5 * norm(cross(points[b] - points[a], points[c] - points[a]));
  // The genus of the surface with its holes closed: each cap a disk (chi 1) on its loop.
  if (r.manifold) {
    const int64_t chi = int64_t(mesh.number_of_vertices()) - int64_t(mesh.number_of_edges()) +
                        int64_t(mesh.number_of_faces()) + int64_t(caps.size());
    r.genus_known = true;
    r.genus = int64_t(r.components) - chi / 2;
  }

  std::vector<Triangle> faces;
  for (const auto& [a, b, c] : triangles) faces.push_back({points[a], points[b], points[c]});
  if (!caps.empty())
    if (const std::string why = check_holes(faces, caps, topology, r); !why.empty())
      return fail(why);
  if (!(r.volume > 0)) return fail("encloses no volume");
  add_defect_warnings(topology, pairs, merged, r);
  if (out) *out = {std::move(faces), caps, std::move(sharp)};
  return r;
}

// The reference crossing test below: winding_number.hpp's ray_crossing on CGAL's points with
// CGAL's filtered predicates alone.
int reference_orientation_yz(const K::Point_3& u, const K::Point_3& v, const K::Point_3& p) {
  const int o = CGAL::orientation(K::Point_2(u.y(), u.z()), K::Point_2(v.y(), v.z()),
                                  K::Point_2(p.y(), p.z()));
  if (o != 0) return o;
  // det[v - u, q - u] with q = (p.y + e^2, p.z + e^3): its e^2 and e^3 terms, exact in doubles.
  if (u.z() != v.z()) return u.z() > v.z() ? 1 : -1;
  if (u.y() != v.y()) return v.y() > u.y() ? 1 : -1;
  return 0;
}
int reference_crossing(const K::Point_3& a, const K::Point_3& b, const K::Point_3& c,
                       const K::Point_3& p) {
  const int s = reference_orientation_yz(a, b, p);
  if (s == 0 || reference_orientation_yz(b, c, p) != s || reference_orientation_yz(c, a, p) != s)
    return 0;
  return int(CGAL::orientation(a, b, c, p)) == -s ? s : 0;
}

// The winding number of a closed triangle mesh around a point, decided exactly: the signed
// crossings of the ray from the point along +x (reference_crossing), the triangles the ray
// meets found by CGAL's AABB tree. The crossing test of self-intersecting meshes before
// WindingNumber, kept as the reference that tests and benchmarks compare it with.
class ExactWindingNumber {
 public:
  explicit ExactWindingNumber(Triangles triangles) : triangles_(std::move(triangles)) {
    tree_.insert(triangles_.cbegin(), triangles_.cend());
    tree_.build();
  }
  ExactWindingNumber(const ExactWindingNumber&) = delete;  // the tree points into triangles_
  ExactWindingNumber& operator=(const ExactWindingNumber&) = delete;

  int operator()(const K::Point_3& p) const {
    int winding = 0;
    // The tree's exact ray tests find every triangle that the closed ray from p meets, a
    // superset of those the displaced ray crosses.
    auto add = [&](Triangles::const_iterator t) {
      winding += reference_crossing(t->vertex(0), t->vertex(1), t->vertex(2), p);
    };
    tree_.all_intersected_primitives(K::Ray_3(p, K::Vector_3(1, 0, 0)),
                                     boost::make_function_output_iterator(add));
    return winding;
  }

 private:
  Triangles triangles_;
  TriangleTree tree_;
};

double triangle_area(const Triangle& t) { return 0.5 * norm(cross(t[1] - t[0], t[2] - t[0])); }

class MeshSolid final : public Solid {
 public:
  MeshSolid(MeshParts parts, const MeshReport& report, Transform t)
      : Solid(t),
        winding_(parts.faces, parts.caps),
        volume_(report.volume),
        area_(report.area),
        sharp_(std::move(parts.sharp)),
        surface_(std::move(parts.faces)) {
    // A manifold free of self-intersections (its holes closed by their caps) bounds a solid of
    // its own topology; the union of intersecting parts has a topology the mesh does not tell.
    if (report.genus_known && report.self_intersections == 0)
      euler_ = 2 * (int64_t(report.components) - report.genus);
    for (const auto& cap : parts.caps) surface_.insert(surface_.end(), cap.begin(), cap.end());
    for (const Triangle& s : surface_) {
      triangles_.emplace_back(point(s[0]), point(s[1]), point(s[2]));
      for (const Vec3& v : s) e_ = max(e_, max(v, -v));
      cumulative_.push_back((cumulative_.empty() ? 0.0 : cumulative_.back()) + triangle_area(s));
    }
    tree_.insert(triangles_.cbegin(), triangles_.cend());
    tree_.accelerate_distance_queries();
  }
  MeshSolid(const MeshSolid&) = delete;  // the tree points into triangles_
  MeshSolid& operator=(const MeshSolid&) = delete;

  bool smooth() const override { return sharp_.empty(); }
  std::optional<int64_t> euler_characteristic() const override { return euler_; }
  std::vector<Vec3> feature_points(double spacing) const override {
    std::vector<Vec3> pts;
    const double s = spacing / transform_.scale;
    for (const auto& [a, b] : sharp_) {
      const int m = std::max(1, int(std::ceil(norm(b - a) / s - 1e-9)));
      for (int k = 0; k <= m; ++k) pts.push_back(transform_.apply(a + (double(k) / m) * (b - a)));
    }
    return pts;
  }

 protected:
  double local_signed_distance(Vec3 p) const override {
    const double d = std::sqrt(tree_.squared_distance(point(p)));
    return local_contains(p) ? -d : d;
  }
  // Inside where the generalized winding number exceeds 1/2 (WindingNumber::inside).
  bool local_contains(Vec3 p) const override { return winding_.inside(p); }

  double local_area() const override { return area_; }
  double local_volume() const override { return volume_; }
  Vec3 local_half_extent() const override { return e_; }
  // A point drawn uniformly by area on the faces and the holes' caps.
  SurfacePoint local_sample(Rng& rng) const override {
    const double pick = rng.uniform(0, cumulative_.back());
    const size_t i = size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), pick) -
                            cumulative_.begin());
    const auto& [a, b, c] = surface_[std::min(i, surface_.size() - 1)];
    // Uniform in the triangle: reflect (u, v) beyond the diagonal back inside.
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Vec3 n = cross(b - a, c - a);
    return {a + u * (b - a) + v * (c - a), n / norm(n)};
  }

 private:
  WindingNumber winding_;
  double volume_, area_;
  std::optional<int64_t> euler_;
  std::vector<std::pair<Vec3, Vec3>> sharp_;
  std::vector<Triangle> surface_;  // the faces, then the caps' triangles
  Triangles triangles_;            // the same, for the distance tree
  TriangleTree tree_;
  Vec3 e_;
  std::vector<double> cumulative_;  // running sums of the surface triangles' areas
};

}  // namespace

MeshReport check_mesh(const std::string& path, const MeshRules& rules) {
  return read_and_check(path, rules, std::nullopt, nullptr);
}

std::vector<int> winding_numbers(const std::vector<Vec3>& vertices,
                                 const std::vector<std::array<size_t, 3>>& faces,
                                 const std::vector<Vec3>& queries) {
  Triangles triangles;
  for (const auto& f : faces)
    triangles.emplace_back(point(vertices[f[0]]), point(vertices[f[1]]), point(vertices[f[2]]));
  const ExactWindingNumber winding_number(std::move(triangles));
  std::vector<int> w;
  for (const Vec3& q : queries) w.push_back(winding_number(point(q)));
  return w;
}

std::unique_ptr<Solid> make_mesh_solid(const std::string& path, std::optional<double> fit,
                                       Transform t, const MeshRules& rules, MeshReport* report) {
  MeshParts parts;
  const MeshReport r = read_and_check(path, rules, fit, &parts);
  if (report) *report = r;
  if (!r.acceptable()) throw InputError(r.problem);
  return std::make_unique<MeshSolid>(std::move(parts), r, t);
}

}  // namespace ddmesh
