#include "ddmesh/shapes/mesh_solid.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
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
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "ddmesh/error.hpp"

namespace ddmesh {

namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Vec3 vec(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }

// What is wrong with an OFF file, or "" when nothing is: ddmesh reads ASCII OFF ("OFF" header,
// then V F E, V lines of x y z, F lines of n i_1 .. i_n; anything after those on a line, such
// as colors, is ignored; comments are lines that start with #, as CGAL reads a # elsewhere
// as data). Checked before CGAL reads the file: CGAL 5.5's OFF
// reader converts face indices such as -1 or 1e30 to unsigned integers and multiplies the
// header's counts, the unused edge count too, in int (undefined behavior, found by
// fuzz/fuzz_mesh.cpp), and reserves
// memory for whatever counts the header claims.
std::string diagnose_off(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  std::string line;
  long number = 0;
  while (std::getline(in, line)) {  // first: every # starts its line
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos && hash != line.find_first_not_of(" \t\r\v\f"))
      return "line " + std::to_string(number) +
             ": a # that does not start its line (ddmesh reads comments only on lines of their "
             "own)";
  }
  in.clear();
  in.seekg(0);
  number = 0;
  auto next_line = [&](std::vector<std::string>& tokens) {  // the next line with tokens
    while (std::getline(in, line)) {
      ++number;
      line = line.substr(0, line.find('#'));
      std::istringstream words(line);
      tokens.clear();
      for (std::string w; words >> w;) tokens.push_back(w);
      if (!tokens.empty()) return true;
    }
    return false;
  };
  auto count = [](const std::string& w, long& out) {  // a non-negative decimal integer
    if (w.empty() || w.size() > 12 || w.find_first_not_of("0123456789") != std::string::npos)
      return false;
    out = std::stol(w);
    return true;
  };
  const std::string at_line = "line ";
  std::vector<std::string> t;
  if (!next_line(t)) return "the file is empty";
  if (t[0] != "OFF")
    return "no OFF header (ddmesh reads ASCII OFF; COFF, NOFF, 4OFF and binary OFF are not read)";
  t.erase(t.begin());
  if (t.empty() && !next_line(t)) return "truncated in the header";
  long nv = -1, nf = -1, ne = -1;
  if (t.size() < 3 || !count(t[0], nv) || !count(t[1], nf) || !count(t[2], ne))
    return at_line + std::to_string(number) +
           ": the header's counts are not three non-negative integers";
  // CGAL doubles the edge count (which it does not use) in an int.
  if (ne > 1073741823)
    return at_line + std::to_string(number) + ": the header's edge count " + std::to_string(ne) +
           " is more than ddmesh reads (at most 1073741823; the count is not used)";
  // Each vertex takes at least 6 bytes ("0 0 0\n"), each face 8 ("3 0 1 2\n").
  if (ec || double(nv) * 6 + double(nf) * 8 > double(bytes))
    return "the header claims " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
           " faces, more than the file's " + std::to_string(bytes) + " bytes can hold";
  for (long v = 0; v < nv; ++v) {
    if (!next_line(t))
      return "truncated: the file ends in vertex " + std::to_string(v) + " of " +
             std::to_string(nv);
    if (t.size() < 3)
      return at_line + std::to_string(number) + ": vertex " + std::to_string(v) +
             " has fewer than 3 coordinates";
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      const double x = std::strtod(t[k].c_str(), &end);
      if (*end != 0 || !std::isfinite(x))
        return "vertex " + std::to_string(v) + " has a non-finite or unreadable coordinate '" +
               t[k] + "'";
    }
  }
  for (long f = 0; f < nf; ++f) {
    if (!next_line(t))
      return "truncated: the file ends before face " + std::to_string(f) + " of " +
             std::to_string(nf);
    long n = 0;
    if (!count(t[0], n) || n < 3 || n > 1000 || long(t.size()) < n + 1)
      return at_line + std::to_string(number) + ": face " + std::to_string(f) +
             " does not start with a vertex count of 3 to 1000 followed by as many indices";
    for (long k = 1; k <= n; ++k) {
      long i = -1;
      if (!count(t[k], i) || i >= nv)
        return "face " + std::to_string(f) + " refers to vertex " + t[k] +
               ", which does not exist (" + std::to_string(nv) + " vertices)";
    }
  }
  return "";
}

// What is wrong with a PLY file's header for CGAL 5.5's reader, or "" when nothing is. That
// reader trusts the header: a property before any element, or x, y, z declared as integers,
// make it write through an empty vector or call through a null pointer (both found by
// fuzz/fuzz_mesh.cpp). So only the layouts it reads safely pass: a `vertex` element with
// float or double x, y, z (and optional normals, uchar colors), a `face` element with a list
// of int or uint `vertex_indices` (or `vertex_index`) counted by a uchar or an int, and, on
// either, other scalar properties (which it skips).
std::string diagnose_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  std::string line, element;
  bool format = false;
  bool has_x = false, has_y = false, has_z = false, has_faces = false;
  auto is_real = [](const std::string& t) {
    return t == "float" || t == "float32" || t == "double" || t == "float64";
  };
  auto is_int = [](const std::string& t) {
    return t == "int" || t == "int32" || t == "uint" || t == "uint32";
  };
  auto is_scalar = [&](const std::string& t) {
    return is_real(t) || is_int(t) || t == "char" || t == "int8" || t == "uchar" || t == "uint8" ||
           t == "short" || t == "int16" || t == "ushort" || t == "uint16";
  };
  for (int number = 1; std::getline(in, line) && number < 100000; ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    const std::string at = "PLY header line " + std::to_string(number) + ": ";
    if (number == 1) {
      if (keyword != "ply" || words >> keyword) return at + "the file does not start with 'ply'";
      continue;
    }
    if (keyword == "format") {
      std::string kind, version;
      words >> kind >> version;
      if ((kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian") ||
          version != "1.0")
        return at + "unknown format '" + kind + " " + version + "'";
      format = true;
      continue;
    }
    if (keyword != "comment" && keyword != "obj_info" && !format)
      return at + "'" + keyword + "' before the format line";
    if (keyword == "end_header") {
      if (!(has_x && has_y && has_z)) return at + "no float x, y and z on the vertices";
      if (!has_faces) return at + "no face element with a vertex_indices list";
      return "";
    }
    if (keyword == "element") {
      std::string n;
      words >> element >> n;
      if (element != "vertex" && element != "face")
        return at + "element '" + element + "' (ddmesh reads vertex and face)";
      // Every record takes at least a byte: a larger count is a lie CGAL would allocate for.
      if (n.empty() || n.size() > 18 || n.find_first_not_of("0123456789") != std::string::npos ||
          ec || std::stoull(n) > bytes)
        return at + "element " + element + " has the count '" + n +
               "', not an integer the file's " + std::to_string(bytes) + " bytes can hold";
    } else if (keyword == "property") {
      if (element.empty()) return at + "a property before any element";
      std::string type, name;
      words >> type;
      if (type == "list") {
        std::string count, index;
        words >> count >> index >> name;
        if (element != "face" || (name != "vertex_indices" && name != "vertex_index") ||
            !(count == "uchar" || count == "uint8" || is_int(count)) || !is_int(index))
          return at + "list property '" + name + "' (ddmesh reads a face's vertex_indices, " +
                 "counted by uchar or int, of int or uint)";
        has_faces = true;
        continue;
      }
      words >> name;
      if (!is_scalar(type)) return at + "property '" + name + "' of unknown type '" + type + "'";
      const bool coordinate = name == "x" || name == "y" || name == "z";
      const bool normal = name == "nx" || name == "ny" || name == "nz";
      const bool color = name == "red" || name == "green" || name == "blue" || name == "alpha";
      if (element == "vertex" && (coordinate || normal) && !is_real(type))
        return at + "vertex property '" + name + "' must be float or double, not " + type;
      if (color && type != "uchar" && type != "uint8")
        return at + "color property '" + name + "' must be uchar, not " + type;
      if (element == "vertex") {
        has_x = has_x || name == "x";
        has_y = has_y || name == "y";
        has_z = has_z || name == "z";
      }
    }
  }
  return "";  // no header end: CGAL refuses the file itself
}

// Reads the file as a polygon soup and checks it, building the mesh when it is acceptable.
MeshReport read_and_check(const std::string& path, Mesh* out, bool allow_self_intersections) {
  MeshReport r;
  auto fail = [&](const std::string& why) {
    r.problem = path + ": " + why;
    return r;
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return fail("no such mesh file");
  std::vector<K::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool read = false;
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension == ".ply" || extension == ".PLY")
    if (const std::string why = diagnose_ply_header(path); !why.empty()) return fail(why);
  if (extension == ".off" || extension == ".OFF")
    if (const std::string why = diagnose_off(path); !why.empty()) return fail(why);
  try {
    read = CGAL::IO::read_polygon_soup(path, points, polygons);
  } catch (const std::exception& e) {
    return fail(std::string("cannot be read: ") + e.what());
  }
  if (!read) {
    return fail(
        "cannot be read as OFF, OBJ, STL or PLY (unknown extension, or a malformed or "
        "truncated file)");
  }
  if (points.empty() || polygons.empty()) return fail("the mesh is empty");
  for (size_t v = 0; v < points.size(); ++v)
    if (!is_finite(vec(points[v])))
      return fail("vertex " + std::to_string(v) + " has a non-finite coordinate");
  for (size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() < 3)
      return fail("face " + std::to_string(f) + " has fewer than 3 vertices");
    for (size_t v : polygons[f])
      if (v >= points.size())
        return fail("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                    ", which does not exist (" + std::to_string(points.size()) + " vertices)");
  }
  // Edge use in the soup: 1 means a boundary (open), more than 2 a non-manifold edge.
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
  r.vertices = points.size();
  if (!r.manifold) return fail("not manifold: " + nonmanifold_edge);
  if (!r.closed) return fail("not closed: " + open_edge + " has no neighbor");

  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  PMP::triangulate_faces(mesh);
  r.faces = mesh.number_of_faces();
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  r.self_intersections = pairs.size();
  auto property = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:component", 0).first;
  r.components = PMP::connected_components(mesh, property);
  const int64_t chi = int64_t(mesh.number_of_vertices()) - int64_t(mesh.number_of_edges()) +
                      int64_t(mesh.number_of_faces());
  r.genus = int64_t(r.components) - chi / 2;
  r.volume = PMP::volume(mesh);
  if (r.volume < 0) {  // inward facing: turn it around
    PMP::reverse_face_orientations(mesh);
    r.volume = -r.volume;
  }
  r.area = PMP::area(mesh);
  r.lo = r.hi = vec(mesh.point(*mesh.vertices().begin()));
  for (auto v : mesh.vertices()) {
    r.lo = min(r.lo, vec(mesh.point(v)));
    r.hi = max(r.hi, vec(mesh.point(v)));
  }
  const double cos_sharp = std::cos(kSharpAngleDeg * std::numbers::pi / 180);
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    const K::Vector_3 n1 = PMP::compute_face_normal(mesh.face(h), mesh);
    const K::Vector_3 n2 = PMP::compute_face_normal(mesh.face(mesh.opposite(h)), mesh);
    r.sharp_edges += n1 * n2 < cos_sharp;
  }
  if (r.self_intersections && !allow_self_intersections)
    return fail("self-intersecting: faces " + std::to_string(size_t(pairs[0].first)) + " and " +
                std::to_string(size_t(pairs[0].second)) + " intersect (" +
                std::to_string(pairs.size()) + " pairs in all)");
  if (!(r.volume > 0)) return fail("encloses no volume");
  if (out) *out = std::move(mesh);
  return r;
}

class MeshSolid final : public Solid {
 public:
  MeshSolid(Mesh mesh, const MeshReport& report, Transform t)
      : Solid(t),
        mesh_(std::move(mesh)),
        volume_(report.volume),
        area_(report.area),
        euler_(2 * (int64_t(report.components) - report.genus)),
        winding_(report.self_intersections > 0) {
    tree_.insert(faces(mesh_).first, faces(mesh_).second, mesh_);
    tree_.accelerate_distance_queries();
    side_ = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, K>>(tree_);
    for (auto v : mesh_.vertices()) e_ = max(e_, max(vec(mesh_.point(v)), -vec(mesh_.point(v))));
    for (auto f : mesh_.faces()) {
      const auto h = mesh_.halfedge(f);
      const K::Triangle_3 tri(mesh_.point(mesh_.source(h)), mesh_.point(mesh_.target(h)),
                              mesh_.point(mesh_.target(mesh_.next(h))));
      triangles_.push_back(f);
      cumulative_.push_back((cumulative_.empty() ? 0.0 : cumulative_.back()) +
                            std::sqrt(tri.squared_area()));
    }
    const double cos_sharp = std::cos(kSharpAngleDeg * std::numbers::pi / 180);
    for (auto e : mesh_.edges()) {
      const auto h = mesh_.halfedge(e);
      const K::Vector_3 n1 = PMP::compute_face_normal(mesh_.face(h), mesh_);
      const K::Vector_3 n2 = PMP::compute_face_normal(mesh_.face(mesh_.opposite(h)), mesh_);
      if (n1 * n2 < cos_sharp)
        sharp_.push_back({vec(mesh_.point(mesh_.source(h))), vec(mesh_.point(mesh_.target(h)))});
    }
  }
  bool smooth() const override { return sharp_.empty(); }
  std::optional<int64_t> euler_characteristic() const override {
    if (winding_) return std::nullopt;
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
    const double d = std::sqrt(tree_.squared_distance(K::Point_3(p.x, p.y, p.z)));
    return local_contains(p) ? -d : d;
  }
  bool local_contains(Vec3 p) const override {  // without the distance query
    return winding_ ? winding_number(p) != 0
                    : (*side_)(K::Point_3(p.x, p.y, p.z)) == CGAL::ON_BOUNDED_SIDE;
  }
  // The winding number of the (outward oriented) surface around p: the crossings of a ray
  // from p, each +1 where the ray leaves through a face and -1 where it enters. It is the
  // inside test of a self-intersecting mesh, where the parity of crossings (Side_of_
  // triangle_mesh) would call the overlap of two parts outside. A ray that passes closer
  // than 1e-9 of a face's size to an edge is not trusted; the next direction is tried.
  int winding_number(Vec3 p) const {
    static constexpr std::array<std::array<double, 3>, 4> kDirections = {{{0.5773, 0.5774, 0.5773},
                                                                          {-0.2673, 0.8018, 0.5345},
                                                                          {0.8165, -0.4082, 0.4082},
                                                                          {-0.6, -0.48, 0.64}}};
    for (const auto& dir : kDirections) {
      const Vec3 d{dir[0], dir[1], dir[2]};
      const K::Ray_3 ray(K::Point_3(p.x, p.y, p.z), K::Vector_3(d.x, d.y, d.z));
      std::vector<Tree::Primitive_id> hit;
      tree_.all_intersected_primitives(ray, std::back_inserter(hit));
      int winding = 0;
      bool trusted = true;
      for (auto f : hit) {
        const auto h = mesh_.halfedge(f);
        const Vec3 a = vec(mesh_.point(mesh_.source(h))), b = vec(mesh_.point(mesh_.target(h))),
                   c = vec(mesh_.point(mesh_.target(mesh_.next(h))));
        // Moeller-Trumbore: the ray's crossing in barycentric coordinates (u, v).
        const Vec3 e1 = b - a, e2 = c - a, s = cross(d, e2);
        const double det = dot(e1, s);
        const Vec3 t = p - a, r = cross(t, e1);
        const double u = dot(t, s) / det, v = dot(d, r) / det, w = 1 - u - v;
        if (!(std::fabs(det) > 1e-12 * dot(e1, e1)) || std::min({u, v, w}) < 1e-9) {
          trusted = false;
          break;
        }
        winding += det > 0 ? -1 : 1;  // det > 0: the ray enters against the outward normal
      }
      if (trusted) return winding;
    }
    return (*side_)(K::Point_3(p.x, p.y, p.z)) == CGAL::ON_BOUNDED_SIDE ? 1 : 0;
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
  bool winding_;  // self-intersecting: inside where the winding number is not 0
  Vec3 e_;
  std::vector<Mesh::Face_index> triangles_;
  std::vector<double> cumulative_;  // running sums of the triangles' areas
  std::vector<std::pair<Vec3, Vec3>> sharp_;
};

}  // namespace

MeshReport check_mesh(const std::string& path) { return read_and_check(path, nullptr, false); }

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
