#include "ddmesh/shapes/mesh_solid.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <map>
#include <numbers>

#include "ddmesh/error.hpp"
#include "ddmesh/io/mesh_file.hpp"

namespace ddmesh {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
using Triangles = std::vector<K::Triangle_3>;
using TriangleTree = CGAL::AABB_tree<
    CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>>>;

Vec3 vec(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }
K::Point_3 point(Vec3 p) { return {p.x, p.y, p.z}; }

// What is wrong with how the polygons share edges, or "": an edge used once is a boundary
// (open), more than twice non-manifold; sets r.closed and r.manifold.
std::string check_closed_and_manifold(const std::vector<std::vector<size_t>>& polygons,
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
  r.closed = true;
  r.manifold = true;
  std::string open_edge, nonmanifold_edge;
  for (const auto& [e, u] : uses) {
    const std::string name = "edge (" + std::to_string(e.first) + ", " + std::to_string(e.second) +
                             ") of face " + std::to_string(u.second);
    if (u.first == 1 && r.closed) {
      r.closed = false;
      open_edge = name;
    }
    if (u.first > 2 && r.manifold) {
      r.manifold = false;
      nonmanifold_edge = name + " is shared by " + std::to_string(u.first) + " faces";
    }
  }
  if (r.manifold && !PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    r.manifold = false;
    nonmanifold_edge =
        "a vertex joins separate fans of faces, or faces are oriented inconsistently";
  }
  if (!r.manifold) return "not manifold: " + nonmanifold_edge;
  if (!r.closed) return "not closed: " + open_edge + " has no neighbor";
  return "";
}

// The soup, a closed manifold polygon mesh, as a triangle mesh (polygons triangulated).
Mesh triangulated_mesh(const PolygonSoup& soup) {
  std::vector<K::Point_3> points;
  for (const Vec3& p : soup.points) points.push_back(point(p));
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, soup.polygons, mesh);
  PMP::triangulate_faces(mesh);
  return mesh;
}

// Sets r.components and r.genus (components - chi / 2) of a closed triangle mesh.
void measure_topology(Mesh& mesh, MeshReport& r) {
  auto property = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:component", 0).first;
  r.components = PMP::connected_components(mesh, property);
  mesh.remove_property_map(property);
  const int64_t chi = int64_t(mesh.number_of_vertices()) - int64_t(mesh.number_of_edges()) +
                      int64_t(mesh.number_of_faces());
  r.genus = int64_t(r.components) - chi / 2;
}

// Turns the mesh outward if it faces inward; sets r.volume (then >= 0), r.area, r.lo, r.hi.
void orient_outward_and_measure(Mesh& mesh, MeshReport& r) {
  r.volume = PMP::volume(mesh);
  if (r.volume < 0) {
    PMP::reverse_face_orientations(mesh);
    r.volume = -r.volume;
  }
  r.area = PMP::area(mesh);
  r.lo = r.hi = vec(mesh.point(*mesh.vertices().begin()));
  for (auto v : mesh.vertices()) {
    r.lo = min(r.lo, vec(mesh.point(v)));
    r.hi = max(r.hi, vec(mesh.point(v)));
  }
}

// The edges (end points) of a closed triangle mesh whose faces' normals make an angle of more
// than kSharpAngleDeg.
std::vector<std::pair<Vec3, Vec3>> sharp_edges(const Mesh& mesh) {
  const double cos_sharp = std::cos(kSharpAngleDeg * std::numbers::pi / 180);
  std::vector<std::pair<Vec3, Vec3>> sharp;
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    const K::Vector_3 n1 = PMP::compute_face_normal(mesh.face(h), mesh);
    const K::Vector_3 n2 = PMP::compute_face_normal(mesh.face(mesh.opposite(h)), mesh);
    if (n1 * n2 < cos_sharp)
      sharp.push_back({vec(mesh.point(mesh.source(h))), vec(mesh.point(mesh.target(h)))});
  }
  return sharp;
}

// Reads the file and checks it (the report), building the outward oriented triangle mesh in
// `out` when it is acceptable.
MeshReport read_and_check(const std::string& path, Mesh* out, bool allow_self_intersections) {
  MeshReport r;
  auto fail = [&](const std::string& why) {
    r.problem = path + ": " + why;
    return r;
  };
  PolygonSoup soup;
  if (const std::string why = read_polygon_soup(path, soup); !why.empty()) return fail(why);
  const std::string topology = check_closed_and_manifold(soup.polygons, r);
  r.vertices = soup.points.size();
  if (!topology.empty()) return fail(topology);
  Mesh mesh = triangulated_mesh(soup);
  r.faces = mesh.number_of_faces();
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  r.self_intersections = pairs.size();
  measure_topology(mesh, r);
  orient_outward_and_measure(mesh, r);
  r.sharp_edges = sharp_edges(mesh).size();
  if (r.self_intersections && !allow_self_intersections)
    return fail("self-intersecting: faces " + std::to_string(size_t(pairs[0].first)) + " and " +
                std::to_string(size_t(pairs[0].second)) + " intersect (" +
                std::to_string(pairs.size()) + " pairs in all)");
  if (!(r.volume > 0)) return fail("encloses no volume");
  if (out) *out = std::move(mesh);
  return r;
}

// Sign of the orientation of the projections on the yz plane of u, v and p displaced by the
// symbolic perturbation below, 0 only when u and v project to the same point.
int perturbed_orientation_yz(const K::Point_3& u, const K::Point_3& v, const K::Point_3& p) {
  const int o = CGAL::orientation(K::Point_2(u.y(), u.z()), K::Point_2(v.y(), v.z()),
                                  K::Point_2(p.y(), p.z()));
  if (o != 0) return o;
  // det[v - u, q - u] with q = (p.y + e^2, p.z + e^3): its e^2 and e^3 terms, exact in doubles.
  if (u.z() != v.z()) return u.z() > v.z() ? 1 : -1;
  if (u.y() != v.y()) return v.y() > u.y() ? 1 : -1;
  return 0;
}

// The signed crossing of the ray from p along +x with the triangle (a, b, c), all under the
// symbolic perturbation below: sign of the x component of the triangle's normal
// (b - a) x (c - a) when the ray crosses it (+1 where it leaves through an outward face),
// else 0.
int ray_crossing(const K::Point_3& a, const K::Point_3& b, const K::Point_3& c,
                 const K::Point_3& p) {
  const int s = perturbed_orientation_yz(a, b, p);  // the x component's sign when p is inside
  if (s == 0 || perturbed_orientation_yz(b, c, p) != s || perturbed_orientation_yz(c, a, p) != s)
    return 0;
  // The plane is ahead of p along +x when orientation(a, b, c, p) = -s; a p on the plane,
  // displaced by e along x, is beyond it.
  return int(CGAL::orientation(a, b, c, p)) == -s ? s : 0;
}

// The winding number of a closed triangle mesh around a point, decided exactly: the signed
// crossings of the ray from the point along +x, each by exact orientation signs (CGAL's
// filtered predicates). Simulation of Simplicity (Edelsbrunner and Muecke 1990) applied to the
// query point alone decides the degenerate cases: the point stands for p + (e, e^2, e^3),
// e -> 0+, which lies on the plane of no face of non-zero area (a point on the surface is
// decided as that displaced point), and whose ray meets no edge or vertex, so that each
// crossing is one face's (a face of zero area is crossed by no ray).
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
      winding += ray_crossing(t->vertex(0), t->vertex(1), t->vertex(2), p);
    };
    tree_.all_intersected_primitives(K::Ray_3(p, K::Vector_3(1, 0, 0)),
                                     boost::make_function_output_iterator(add));
    return winding;
  }

 private:
  Triangles triangles_;
  TriangleTree tree_;
};

Triangles triangles_of(const Mesh& mesh) {
  Triangles triangles;
  for (auto f : mesh.faces()) {
    const auto h = mesh.halfedge(f);
    triangles.emplace_back(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                           mesh.point(mesh.target(mesh.next(h))));
  }
  return triangles;
}

class MeshSolid final : public Solid {
 public:
  MeshSolid(Mesh mesh, const MeshReport& report, Transform t)
      : Solid(t),
        mesh_(std::move(mesh)),
        volume_(report.volume),
        area_(report.area),
        euler_(2 * (int64_t(report.components) - report.genus)),
        sharp_(sharp_edges(mesh_)) {
    tree_.insert(faces(mesh_).first, faces(mesh_).second, mesh_);
    tree_.accelerate_distance_queries();
    side_ = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, K>>(tree_);
    if (report.self_intersections > 0)
      winding_number_ = std::make_unique<ExactWindingNumber>(triangles_of(mesh_));
    for (auto v : mesh_.vertices()) e_ = max(e_, max(vec(mesh_.point(v)), -vec(mesh_.point(v))));
    for (auto f : mesh_.faces()) {
      const auto h = mesh_.halfedge(f);
      const K::Triangle_3 tri(mesh_.point(mesh_.source(h)), mesh_.point(mesh_.target(h)),
                              mesh_.point(mesh_.target(mesh_.next(h))));
      triangles_.push_back(f);
      cumulative_.push_back((cumulative_.empty() ? 0.0 : cumulative_.back()) +
                            std::sqrt(tri.squared_area()));
    }
  }
  bool smooth() const override { return sharp_.empty(); }
  std::optional<int64_t> euler_characteristic() const override {
    if (winding_number_) return std::nullopt;
    return euler_;
  }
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
  // Self-intersecting: inside where the winding number is not 0, so that where two parts
  // overlap is inside (the parity of crossings, Side_of_triangle_mesh, would call it outside).
  bool local_contains(Vec3 p) const override {  // without the distance query
    return winding_number_ ? (*winding_number_)(point(p)) != 0
                           : (*side_)(point(p)) == CGAL::ON_BOUNDED_SIDE;
  }

  double local_area() const override { return area_; }
  double local_volume() const override { return volume_; }
  Vec3 local_half_extent() const override { return e_; }
  SurfacePoint local_sample(Rng& rng) const override {
    const double pick = rng.uniform(0, cumulative_.back());
    const size_t i = size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), pick) -
                            cumulative_.begin());
    const auto f = triangles_[std::min(i, triangles_.size() - 1)];
    const auto h = mesh_.halfedge(f);
    const Vec3 a = vec(mesh_.point(mesh_.source(h))), b = vec(mesh_.point(mesh_.target(h))),
               c = vec(mesh_.point(mesh_.target(mesh_.next(h))));
    // Uniform in the triangle: reflect (u, v) beyond the diagonal back inside.
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Vec3 n = cross(b - a, c - a);
    return {a + u * (b - a) + v * (c - a), n / norm(n)};
  }

 private:
  Mesh mesh_;
  Tree tree_;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, K>> side_;
  double volume_, area_;
  int64_t euler_;
  std::vector<std::pair<Vec3, Vec3>> sharp_;
  std::unique_ptr<ExactWindingNumber> winding_number_;  // only for a self-intersecting mesh
  Vec3 e_;
  std::vector<Mesh::Face_index> triangles_;
  std::vector<double> cumulative_;  // running sums of the triangles' areas
};

}  // namespace

MeshReport check_mesh(const std::string& path) { return read_and_check(path, nullptr, false); }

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
                                       Transform t, bool allow_self_intersections) {
  Mesh mesh;
  MeshReport report = read_and_check(path, &mesh, allow_self_intersections);
  if (!report.acceptable()) throw InputError(report.problem);
  if (fit) {
    const Vec3 center = 0.5 * (report.lo + report.hi), size = report.hi - report.lo;
    const double s = *fit / std::max({size.x, size.y, size.z});
    for (auto v : mesh.vertices()) {
      const Vec3 p = s * (vec(mesh.point(v)) - center);
      mesh.point(v) = K::Point_3(p.x, p.y, p.z);
    }
    report.volume *= s * s * s;
    report.area *= s * s;
  }
  return std::make_unique<MeshSolid>(std::move(mesh), report, t);
}

}  // namespace ddmesh
