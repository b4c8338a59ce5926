#include "inside_test.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/io/mesh_file.hpp"
#include "ddmesh/scene/scene.hpp"
#include "ddmesh/shapes/mesh_solid.hpp"

namespace ddmesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_face_graph_triangle_primitive<Mesh>>>;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty()
             ? 0.0
             : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

// Seconds of one call of f.
template <typename F>
double timed(F f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int bench_inside(const InsideBenchOptions& o) {
  std::printf(
      "inside test per query at frame 0's circumcenters, spacing %.3g of the largest side, "
      "median of %d runs, 1 thread\n",
      o.spacing, o.repeat);
  std::printf("%-14s %9s %11s %11s %11s %9s %9s\n", "mesh", "queries", "side_of_us", "crossing_us",
              "winding_us", "vs_today", "differ");
  for (const std::string& path : o.meshes) {
    const MeshReport report = check_mesh(path);
    if (!report.acceptable()) throw InputError(report.problem);
    const Vec3 size = report.hi - report.lo;
    const double h = o.spacing * std::max({size.x, size.y, size.z});
    const Scene scene = parse_scene(
        {{"spacing", h},
         {"domain_margin", 10 * h},
         {"objects",
          {{{"shape", "mesh"}, {"path", path}, {"material", 1}, {"sampling", "blue_noise"}}}}},
        path);
    const Frame f = initial_frame(scene, 1);
    std::vector<Vec3> queries;
    for (const auto& c : f.mesh.cells)
      queries.push_back(circumcenter({f.points.positions[c[0]], f.points.positions[c[1]],
                                      f.points.positions[c[2]], f.points.positions[c[3]]}));
    // Today's tests, on the mesh as the file has it (a mesh solid's frame is its file's).
    PolygonSoup soup;
    read_polygon_soup(path, soup);
    std::vector<K::Point_3> points;
    for (const Vec3& p : soup.points) points.emplace_back(p.x, p.y, p.z);
    Mesh mesh;
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, soup.polygons, mesh);
    CGAL::Polygon_mesh_processing::triangulate_faces(mesh);
    std::vector<std::array<size_t, 3>> triangles;
    for (auto face : mesh.faces()) {
      const auto e = mesh.halfedge(face);
      triangles.push_back(
          {size_t(mesh.source(e)), size_t(mesh.target(e)), size_t(mesh.target(mesh.next(e)))});
    }
    std::vector<Vec3> vertices;
    for (auto v : mesh.vertices())
      vertices.push_back({mesh.point(v).x(), mesh.point(v).y(), mesh.point(v).z()});
    const Solid& solid = *scene.objects[0].solid;
    std::vector<double> side_s, crossing_s, winding_s;
    std::vector<uint8_t> side(queries.size()), winding(queries.size());
    std::vector<int> crossings;
    const Tree tree(faces(mesh).first, faces(mesh).second, mesh);
    const CGAL::Side_of_triangle_mesh<Mesh, K> side_of(tree);
    for (int r = 0; r < o.repeat; ++r) {
      side_s.push_back(timed([&] {
        for (size_t i = 0; i < queries.size(); ++i)
          side[i] = side_of(K::Point_3(queries[i].x, queries[i].y, queries[i].z)) ==
                    CGAL::ON_BOUNDED_SIDE;
      }));
      crossing_s.push_back(
          timed([&] { crossings = winding_numbers(vertices, triangles, queries); }));
      winding_s.push_back(timed([&] {
        for (size_t i = 0; i < queries.size(); ++i) winding[i] = solid.contains(queries[i]);
      }));
    }
    // Today's test of this mesh: parity for a sound mesh, crossings != 0 for a self-intersecting
    // one.
    const bool sound = report.self_intersections == 0;
    size_t differ = 0;
    for (size_t i = 0; i < queries.size(); ++i)
      differ += winding[i] != (sound ? side[i] : uint8_t(crossings[i] != 0));
    const double n = double(queries.size()), us = 1e6 / n;
    const double today = sound ? median(side_s) : median(crossing_s);
    std::printf("%-14s %9zu %11.3f %11.3f %11.3f %8.2fx %9zu\n",
                path.substr(path.find_last_of('/') + 1).c_str(), queries.size(),
                median(side_s) * us, median(crossing_s) * us, median(winding_s) * us,
                median(winding_s) / today, differ);
  }
  std::printf(
      "vs_today: the winding number's time over today's test of that mesh (side_of for a "
      "closed mesh free of self-intersections, crossing for the others); differ: queries "
      "whose inside differs from today's\n");
  return 0;
}

}  // namespace ddmesh
