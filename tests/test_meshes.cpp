// Triangle-mesh solids: `ddmesh check`, bad meshes refused, a mesh sampled into a closed surface,
// the generalized winding number against exact crossings and solid angles, meshes from the
// wild (holes, overlapping parts) and the automatic choice of sampling.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/random.hpp"
#include "ddmesh/frame/simulation.hpp"
#include "ddmesh/io/mesh_file.hpp"
#include "ddmesh/scene/scene.hpp"
#include "ddmesh/shapes/mesh_solid.hpp"
#include "ddmesh/shapes/winding_number.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace ddmesh;

namespace {

using test_support::Result;
using test_support::run;
using test_support::temp_dir;

using Tri = std::array<int, 3>;

std::string off(const std::vector<Vec3>& v, const std::vector<Tri>& f) {
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << v.size() << " " << f.size() << " 0\n";
  for (const Vec3& p : v) s << p.x << " " << p.y << " " << p.z << "\n";
  for (const Tri& t : f) s << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return s.str();
}

// A triangle mesh: its points, and its faces as indices into them.
struct Triangles {
  std::vector<Vec3> v;
  std::vector<Tri> f;
};

// An octahedron subdivided `levels` times and pushed onto the sphere of radius r.
Triangles icosphere(double r, int levels) {
  std::vector<Vec3> v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<Tri> f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                        {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(0.5 * (v[a] + v[b]));
      return mid[key] = int(v.size()) - 1;
    };
    std::vector<Tri> next;
    for (const Tri& t : f) {
      const int a = middle(t[0], t[1]), b = middle(t[1], t[2]), c = middle(t[2], t[0]);
      next.insert(next.end(), {{t[0], a, c}, {t[1], b, a}, {t[2], c, b}, {a, b, c}});
    }
    f = next;
  }
  for (Vec3& p : v) p = (r / norm(p)) * p;
  return {v, f};
}

// A tetrahedron's four faces, outward, on vertices base..base+3.
void tetrahedron(Vec3 o, double s, std::vector<Vec3>& v, std::vector<Tri>& f) {
  const int b = int(v.size());
  v.insert(v.end(), {o, o + Vec3{s, 0, 0}, o + Vec3{0, s, 0}, o + Vec3{0, 0, s}});
  f.insert(f.end(),
           {{b, b + 2, b + 1}, {b, b + 1, b + 3}, {b, b + 3, b + 2}, {b + 1, b + 2, b + 3}});
}

}  // namespace

TEST(Meshes, CheckReportsAGoodMesh) {
  const fs::path d = temp_dir("mesh_good");
  auto [v, f] = icosphere(0.6, 3);
  std::ofstream(d / "sphere.off") << off(v, f);
  const MeshReport r = check_mesh((d / "sphere.off").string());
  EXPECT_TRUE(r.acceptable()) << r.problem;
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.manifold);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.faces, f.size());
  EXPECT_NEAR(r.volume, 4.0 / 3.0 * M_PI * 0.216, 0.03 * 4.0 / 3.0 * M_PI * 0.216);
  const Result cli = run("check " + (d / "sphere.off").string());
  EXPECT_EQ(cli.code, 0) << cli.output;
  EXPECT_NE(cli.output.find("genus 0"), std::string::npos) << cli.output;
}

TEST(Meshes, AMeshSceneGivesAClosedSurfaceOfTheMeshVolume) {
  const fs::path d = temp_dir("mesh_scene");
  auto [v, f] = icosphere(0.6, 4);
  std::ofstream(d / "ball.off") << off(v, f);
  std::ofstream(d / "scene.json") << R"({"name": "ball", "spacing": 0.06, "domain_margin": 0.3,
    "objects": [{"shape": "mesh", "path": "ball.off", "material": 1,
                 "transform": {"translate": [0.1, 0, 0]}}]})";
  const Scene s = load_scene((d / "scene.json").string());
  const double volume = check_mesh((d / "ball.off").string()).volume;
  EXPECT_NEAR(s.objects[0].solid->volume(), volume, 1e-9);
  Simulation sim(initial_frame(s, 2), make_motion(s, "scene"), make_locator("walk"), 2);
  const MaterialStats st = sim.measure().materials.at(1);
  EXPECT_TRUE(st.closed);
  EXPECT_EQ(st.components, 1);
  EXPECT_EQ(st.euler_characteristic, 2);
  EXPECT_NEAR(st.volume, volume, 0.03 * volume);
}

TEST(Meshes, FitScalesTheMeshIntoABox) {
  const fs::path d = temp_dir("mesh_fit");
  auto [v, f] = icosphere(3.0, 2);
  std::ofstream(d / "big.off") << off(v, f);
  auto solid = make_mesh_solid((d / "big.off").string(), 1.0, Transform{});
  const auto [lo, hi] = solid->bounding_box();
  EXPECT_NEAR(hi.x - lo.x, 1.0, 1e-9);
  EXPECT_NEAR(lo.x + hi.x, 0.0, 1e-9);
}

// What the strict rules (today's "strict": true; before winding numbers, the only rules)
// refuse, and what is refused anyway: each names the file and the problem, with exit code 2 and
// no output folder; without "strict", a hole that its winding number closes, a non-manifold
// edge and intersecting faces are warnings.
TEST(Meshes, BadMeshesAreRefusedNamingTheProblem) {
  const fs::path d = temp_dir("mesh_bad");
  auto [v, f] = icosphere(0.6, 2);
  const std::string good = off(v, f);
  struct Case {
    std::string text, fragment;        // the file, what ddmesh says of it
    bool strict_only;                  // refused only by the strict rules: a warning without them
    std::string strict_fragment = "";  // what the strict rules say, when not `fragment`
  };
  std::map<std::string, Case> cases;
  {
    auto open = f;
    open.pop_back();
    cases["open"] = {off(v, open), "not closed", true};
  }
  {
    std::vector<Vec3> tv;
    std::vector<Tri> tf;
    tetrahedron({0, 0, 0}, 1, tv, tf);
    // A second tetrahedron sharing the edge (0, 1): that edge has four faces.
    tv.insert(tv.end(), {{0.5, -1, 0}, {0.5, -0.5, -1}});
    tf.insert(tf.end(), {{0, 4, 1}, {0, 5, 4}, {1, 4, 5}, {0, 1, 5}});
    cases["nonmanifold"] = {off(tv, tf), "not manifold", true};
  }
  {
    std::vector<Vec3> tv;
    std::vector<Tri> tf;
    tetrahedron({0, 0, 0}, 1, tv, tf);
    // Its mirror image through vertex 0, sharing only that vertex: two fans of faces there.
    tv.insert(tv.end(), {{-1, 0, 0}, {0, -1, 0}, {0, 0, -1}});
    tf.insert(tf.end(), {{0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}});
    cases["pinched"] = {off(tv, tf), "vertex 0 joins 2 separate fans of faces", true};
  }
  {
    auto flipped = f;
    std::swap(flipped[7][1], flipped[7][2]);
    cases["flipped"] = {off(v, flipped), "are oriented inconsistently across edge (", true};
  }
  {
    std::vector<Vec3> tv;
    std::vector<Tri> tf;
    tetrahedron({0, 0, 0}, 1, tv, tf);
    tetrahedron({0.2, 0.2, 0.2}, 1, tv, tf);
    cases["selfintersecting"] = {off(tv, tf), "overlapping parts", true, "self-intersecting"};
  }
  {
    std::vector<Vec3> tv;
    std::vector<Tri> tf;
    tetrahedron({0, 0, 0}, 1, tv, tf);
    tf.pop_back();  // a quarter of its surface missing: a hole too large to close
    cases["wide_open"] = {off(tv, tf), "too large for its winding number", false, "not closed"};
  }
  {
    auto out_of_range = f;
    out_of_range[3][1] = 999;
    cases["index"] = {off(v, out_of_range), "face 3 refers to vertex 999", false};
  }
  {
    std::string nan = good;
    nan.replace(nan.find('\n', 4) + 1, 1, "nan");
    cases["nan"] = {nan, "vertex 0 has a non-finite", false};
  }
  cases["truncated"] = {good.substr(0, good.size() / 2), "truncated", false};
  cases["empty"] = {"", "empty", false};
  int unmeasured = 0;
  for (const auto& [name, c] : cases) {
    const fs::path mesh = d / (name + ".off");
    std::ofstream(mesh) << c.text;
    const MeshReport r = check_mesh(mesh.string(), {.strict = true});
    EXPECT_FALSE(r.acceptable()) << name;
    const std::string fragment = c.strict_fragment.empty() ? c.fragment : c.strict_fragment;
    EXPECT_NE(r.problem.find(mesh.string()), std::string::npos) << name << ": " << r.problem;
    EXPECT_NE(r.problem.find(fragment), std::string::npos) << name << ": " << r.problem;
    const MeshReport lenient = check_mesh(mesh.string());
    EXPECT_EQ(lenient.acceptable(), c.strict_only) << name << ": " << lenient.problem;
    const std::string said =
        lenient.problem + (lenient.warnings.empty() ? "" : lenient.warnings[0]);
    EXPECT_NE(said.find(c.fragment), std::string::npos) << name << ": " << said;
    const Result strict_cli = run("check --strict " + mesh.string());
    EXPECT_EQ(strict_cli.code, 2) << name << ": " << strict_cli.output;
    if (!r.measured) {  // refused before it was measured: no volume, area or box printed
      ++unmeasured;
      EXPECT_EQ(strict_cli.output.find("volume"), std::string::npos) << strict_cli.output;
      EXPECT_EQ(strict_cli.output.find("bounding box"), std::string::npos) << strict_cli.output;
    }
    const Result cli = run("check " + mesh.string());
    EXPECT_EQ(cli.code, c.strict_only ? 0 : 2) << name << ": " << cli.output;
    EXPECT_NE(cli.output.find(c.fragment), std::string::npos) << name << ": " << cli.output;
    // In a strict scene: exit code 2, the object named, and no output folder.
    std::ofstream(d / "scene.json")
        << R"({"spacing": 0.1, "objects": [{"shape": "mesh", "path": ")" + mesh.string() +
               R"(", "material": 1, "strict": true}]})";
    const Result runr =
        run("run " + (d / "scene.json").string() + " --frames 1 --out " + (d / "out").string());
    EXPECT_EQ(runr.code, 2) << name << ": " << runr.output;
    EXPECT_NE(runr.output.find("objects[0]"), std::string::npos) << name << ": " << runr.output;
    EXPECT_FALSE(fs::exists(d / "out")) << name;
  }
  EXPECT_GT(unmeasured, 0);
  const Result missing = run("check " + (d / "nowhere.off").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("no such mesh file"), std::string::npos) << missing.output;
}

namespace {

// CGAL's sample meshes, extracted by scripts/setup.sh --data; empty when absent.
std::string sample_mesh(const std::string& name) {
  const fs::path p = fs::path(DDMESH_SOURCE_DIR) / "data" / (name + ".off");
  return fs::exists(p) ? p.string() : "";
}

// The first frame's surface stats of one mesh object at spacing h, the mesh's own keys merged in.
MaterialStats first_surface(const std::string& path, double h, const nlohmann::json& keys) {
  nlohmann::json object = {{"shape", "mesh"}, {"path", path}, {"material", 1}};
  object.update(keys);
  const Scene s =
      parse_scene({{"spacing", h}, {"domain_margin", 10 * h}, {"objects", {object}}}, path);
  Simulation sim(initial_frame(s, 2), make_motion(s, path), make_locator("walk"), 2);
  return sim.measure().materials.at(1);
}

}  // namespace

TEST(Meshes, CgalSampleMeshesKeepGenusAndVolumeAtOnePercentSpacing) {
  // name, Euler characteristic of its surface (2 - 2 genus); the rotor's thin blades break under
  // darts at this spacing, so the default sampling ("auto") refines it.
  const std::vector<std::pair<std::string, int>> meshes = {
      {"fandisk", 2}, {"elephant", -4}, {"knot1", 0}, {"anchor", -6}, {"rotor", 0}};
  size_t ran = 0;
  for (const auto& [name, euler] : meshes) {
    const std::string path = sample_mesh(name);
    if (path.empty()) continue;
    ++ran;
    const MeshReport report = check_mesh(path);
    ASSERT_TRUE(report.acceptable()) << report.problem;
    EXPECT_EQ(2 - 2 * report.genus, euler) << name;
    const Vec3 size = report.hi - report.lo;
    const double h = 0.01 * std::max({size.x, size.y, size.z});
    const MaterialStats st = first_surface(path, h, nlohmann::json::object());
    EXPECT_TRUE(st.closed) << name;
    EXPECT_EQ(st.components, 1) << name;
    EXPECT_EQ(st.euler_characteristic, euler) << name;
    EXPECT_NEAR(st.volume, report.volume, 0.03 * report.volume) << name;
  }
  if (ran == 0)
    GTEST_SKIP() << "CGAL's sample meshes are not in data/: run scripts/setup.sh --data";
}

// The rotor's blades are thinner than 1% of its size: darts at that spacing break them (the
// next test), CGAL's Delaunay refinement puts points where they are thin until the surface is
// a manifold close to the mesh.
TEST(Meshes, DelaunayRefinementKeepsTheRotorsThinBladesAtOnePercent) {
  const std::string path = sample_mesh("rotor");
  if (path.empty()) GTEST_SKIP() << "data/rotor.off is absent: run scripts/setup.sh --data";
  const MeshReport report = check_mesh(path);
  ASSERT_TRUE(report.acceptable()) << report.problem;
  ASSERT_EQ(report.genus, 1);
  const MaterialStats st = first_surface(path, 0.01, {{"sampling", "delaunay_refinement"}});
  EXPECT_TRUE(st.manifold()) << st.pinched_vertices << " pinched vertices";
  EXPECT_EQ(st.components, 1);
  EXPECT_EQ(st.euler_characteristic, 0);
  EXPECT_NEAR(st.volume, report.volume, 0.01 * report.volume);
}

// CGAL's own initial points, rays from the middle of the box, miss small pieces away from it;
// ddmesh starts the refinement from points on the whole surface.
TEST(Meshes, DelaunayRefinementFindsEveryPieceOfAMesh) {
  const fs::path d = temp_dir("mesh_pieces");
  std::ofstream off(d / "three_cubes.off");
  off << "OFF\n24 18 0\n";
  const std::array<std::array<double, 2>, 3> cubes = {{{0.0, 1.0}, {3.0, 0.3}, {-2.0, 0.2}}};
  for (const auto& [shift, size] : cubes)
    for (int k = 0; k < 8; ++k)
      off << (k & 1) * size + shift << " " << ((k >> 1) & 1) * size << " " << ((k >> 2) & 1) * size
          << "\n";
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int base : {0, 8, 16})
    for (const auto& q : quads)
      off << "4 " << q[0] + base << " " << q[1] + base << " " << q[2] + base << " " << q[3] + base
          << "\n";
  off.close();
  const MaterialStats st =
      first_surface((d / "three_cubes.off").string(), 0.05, {{"sampling", "delaunay_refinement"}});
  EXPECT_TRUE(st.manifold());
  EXPECT_EQ(st.components, 3);
  EXPECT_EQ(st.euler_characteristic, 6);
  EXPECT_NEAR(st.volume, 1.035, 0.01 * 1.035);  // the small cubes are 2.6% and 0.8% of it
}

// CGAL's cow.off intersects itself where its tail meets its rump, at the root and again lower
// down; in between the tail hangs 0.01 (1% of the cow) behind the rump. So the union of its
// parts, which is the solid, has a tunnel between tail and rump: one handle, Euler
// characteristic 0, although the mesh itself, as a surface, is a sphere.
TEST(Meshes, TheCowAtOnePercentIsAClosedManifoldWithTheTunnelItsMeshEncloses) {
  const std::string path = sample_mesh("cow");
  if (path.empty()) GTEST_SKIP() << "data/cow.off is absent: run scripts/setup.sh --data";
  const auto solid = make_mesh_solid(path, std::nullopt, Transform{});
  EXPECT_LT(solid->signed_distance({-0.432, 0.1, 0}), 0);  // the tail
  EXPECT_GT(solid->signed_distance({-0.421, 0.1, 0}), 0);  // the tunnel
  EXPECT_LT(solid->signed_distance({-0.41, 0.1, 0}), 0);   // the rump
  const MeshReport report = check_mesh(path);
  ASSERT_GT(report.self_intersections, 0u);
  EXPECT_EQ(report.genus, 0);
  const Vec3 size = report.hi - report.lo;
  const double h = 0.01 * std::max({size.x, size.y, size.z});
  const MaterialStats st = first_surface(path, h, nlohmann::json::object());
  EXPECT_TRUE(st.manifold()) << st.pinched_vertices << " pinched vertices";
  EXPECT_EQ(st.components, 1);
  EXPECT_EQ(st.euler_characteristic, 0);
  EXPECT_NEAR(st.volume, report.volume, 0.03 * report.volume);
}

// The built-in cow scenes find data/cow.off from any working directory.
TEST(Meshes, TheBuiltInCowScenesLoadFromAnywhere) {
  if (sample_mesh("cow").empty())
    GTEST_SKIP() << "data/cow.off is absent: run scripts/setup.sh --data";
  const fs::path here = fs::current_path();
  fs::current_path(temp_dir("cow_scenes"));
  for (const char* name : {"cow", "two_cows"}) {
    const Scene s = load_scene(name);
    EXPECT_FALSE(s.objects.empty()) << name;
    for (const auto& o : s.objects) {  // the defaults, the self-intersections a warning
      EXPECT_EQ(o.sampling, Sampling::kAuto) << name;
      ASSERT_EQ(o.warnings.size(), 1u) << name;
      EXPECT_NE(o.warnings[0].find("self-intersecting: "), std::string::npos) << o.warnings[0];
    }
  }
  fs::current_path(here);
}

TEST(Meshes, TheCowIsAcceptedWithItsSelfIntersectionsNamedAndRefusedByTheStrictRules) {
  const std::string path = sample_mesh("cow");
  if (path.empty()) GTEST_SKIP() << "data/cow.off is absent: run scripts/setup.sh --data";
  const MeshReport report = check_mesh(path);
  EXPECT_TRUE(report.acceptable()) << report.problem;
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("self-intersecting: faces "), std::string::npos);
  EXPECT_NE(report.warnings[0].find("(101 pairs in all)"), std::string::npos) << report.warnings[0];
  const Result cli = run("check " + path);
  EXPECT_EQ(cli.code, 0) << cli.output;
  EXPECT_NE(cli.output.find("warning: self-intersecting"), std::string::npos) << cli.output;
  const MeshReport strict = check_mesh(path, {.strict = true});
  EXPECT_FALSE(strict.acceptable());
  EXPECT_NE(strict.problem.find("self-intersecting"), std::string::npos) << strict.problem;
  EXPECT_TRUE(check_mesh(path, {.strict = true, .allow_self_intersections = true}).acceptable());
}

TEST(Meshes, AThinPartThatBreaksIsReported) {
  // The rotor's blades are thinner than 1% of its size: its surface comes out closed (the
  // surface repair sees to that) but with holes through the blades.
  const std::string path = sample_mesh("rotor");
  if (path.empty()) GTEST_SKIP() << "data/rotor.off is absent: run scripts/setup.sh --data";
  const fs::path d = temp_dir("mesh_thin");
  std::ofstream(d / "scene.json") << R"({"name": "rotor", "spacing": 0.01, "domain_margin": 0.1,
    "objects": [{"shape": "mesh", "path": ")" +
                                         path + R"(", "material": 1, "sampling": "blue_noise"}]})";
  const Result r = run("run " + (d / "scene.json").string() + " --frames 1 --quiet --out " +
                       (d / "out").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: material 1: the initial surface has Euler characteristic"),
            std::string::npos)
      << r.output;
  // and says where: a sample of the blade left off the surface.
  EXPECT_NE(r.output.find(" near ("), std::string::npos) << r.output;
  const auto run_json = nlohmann::json::parse(std::ifstream(d / "out" / "run.json"));
  EXPECT_EQ(run_json.at("warnings").size(), 1u);
}

namespace {

using Face = std::array<size_t, 3>;

// The twelve outward triangles of the box [lo, hi], on vertices base..base+7 (vertex k has the
// x of hi when bit 0 is set, y bit 1, z bit 2).
void box(Vec3 lo, Vec3 hi, std::vector<Vec3>& v, std::vector<Face>& f) {
  const size_t b = v.size();
  for (int k = 0; k < 8; ++k)
    v.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
  const size_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                              {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    f.push_back({b + q[0], b + q[1], b + q[2]});
    f.push_back({b + q[0], b + q[2], b + q[3]});
  }
}

// The winding number of a union of boxes around p under the symbolic rule (p stands for
// p + (e, e^2, e^3)): the number of boxes with lo <= p < hi in each coordinate.
int boxes_winding(const std::vector<std::array<Vec3, 2>>& boxes, Vec3 p) {
  int w = 0;
  for (const auto& [lo, hi] : boxes) {
    bool in = true;
    for (int i = 0; i < 3; ++i) in = in && lo[i] <= p[i] && p[i] < hi[i];
    w += in;
  }
  return w;
}

// Whether p lies on the boundary of the box.
bool on_box(const std::array<Vec3, 2>& b, Vec3 p) {
  bool closed = true, face = false;
  for (int i = 0; i < 3; ++i) {
    closed = closed && b[0][i] <= p[i] && p[i] <= b[1][i];
    face = face || p[i] == b[0][i] || p[i] == b[1][i];
  }
  return closed && face;
}

std::string off(const std::vector<Vec3>& v, const std::vector<Face>& f) {
  std::vector<Tri> t;
  for (const Face& x : f) t.push_back({int(x[0]), int(x[1]), int(x[2])});
  return off(v, t);
}

}  // namespace

// Points on the unit cube's faces, edges (the triangles' diagonals too) and vertices, and
// next to them by one ulp: the ray along +x runs in the faces' planes and through edges and
// vertices, so every degenerate case comes up. The winding number is the symbolic rule's
// (exactly decided on the surface) and Side_of_triangle_mesh's off it.
TEST(Meshes, TheExactWindingNumberOfACubeIsDecidedOnItsFacesEdgesAndVertices) {
  std::vector<Vec3> v;
  std::vector<Face> f;
  const std::array<Vec3, 2> cube = {Vec3{0, 0, 0}, Vec3{1, 1, 1}};
  box(cube[0], cube[1], v, f);
  const fs::path d = temp_dir("winding_cube");
  std::ofstream(d / "cube.off") << off(v, f);
  const auto solid = make_mesh_solid((d / "cube.off").string(), std::nullopt, Transform{});
  const std::vector<double> c = {-0.5, std::nextafter(0.0, -1.0), 0, std::nextafter(0.0, 1.0), 0.25,
                                 0.5,  std::nextafter(1.0, 0.0),  1, std::nextafter(1.0, 2.0), 1.5};
  std::vector<Vec3> q;
  for (double x : c)
    for (double y : c)
      for (double z : c) q.push_back({x, y, z});
  const std::vector<int> w = winding_numbers(v, f, q);
  size_t on = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    EXPECT_EQ(w[i], boxes_winding({cube}, q[i])) << q[i].x << " " << q[i].y << " " << q[i].z;
    if (on_box(cube, q[i]))
      ++on;
    else
      EXPECT_EQ(w[i] != 0, solid->contains(q[i])) << q[i].x << " " << q[i].y << " " << q[i].z;
  }
  EXPECT_EQ(on, 6u * 6 * 6 - 4u * 4 * 4);  // the grid points on the surface
}

// On a sphere of 512 triangles (edges in the coordinate planes, vertices on the axes: the ray
// along +x meets them): the winding number agrees with Side_of_triangle_mesh at points next to
// its vertices, edges and faces (1e-15 to 1e-3 away) and anywhere in its box, and is 0 or 1 at
// the vertices themselves, 1 where the displacement along +x goes in.
TEST(Meshes, TheExactWindingNumberAgreesWithSideOfTriangleMeshNearTheSurface) {
  auto [v, t] = icosphere(0.6, 3);
  std::vector<Face> f;
  for (const Tri& x : t) f.push_back({size_t(x[0]), size_t(x[1]), size_t(x[2])});
  const fs::path d = temp_dir("winding_sphere");
  std::ofstream(d / "sphere.off") << off(v, t);
  const auto solid = make_mesh_solid((d / "sphere.off").string(), std::nullopt, Transform{});
  Rng rng(7);
  auto direction = [&] {
    const Vec3 u{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    return u / norm(u);
  };
  std::vector<Vec3> near;  // off the surface
  for (const Face& x : f) {
    const Vec3 a = v[x[0]], b = v[x[1]], c = v[x[2]];
    const Vec3 n = cross(b - a, c - a) / norm(cross(b - a, c - a));
    for (double s : {1e-15, 1e-12, 1e-9, 1e-6, 1e-3})
      for (double sign : {-1.0, 1.0}) {
        near.push_back((a + b + c) / 3 + sign * s * n);
        near.push_back(0.5 * (a + b) + sign * s * direction());
        near.push_back(a + sign * s * direction());
      }
  }
  for (int k = 0; k < 2000; ++k)
    near.push_back({rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7)});
  const std::vector<int> w = winding_numbers(v, f, near);
  size_t inside = 0;
  for (size_t i = 0; i < near.size(); ++i) {
    EXPECT_EQ(w[i], solid->contains(near[i]) ? 1 : 0)
        << near[i].x << " " << near[i].y << " " << near[i].z;
    inside += w[i];
  }
  EXPECT_GT(inside, near.size() / 4);
  EXPECT_LT(inside, 3 * near.size() / 4);
  const std::vector<int> at = winding_numbers(v, f, v);
  for (size_t i = 0; i < v.size(); ++i) {
    EXPECT_TRUE(at[i] == 0 || at[i] == 1) << i;
    if (std::fabs(v[i].x) > 0.3 * 0.6) EXPECT_EQ(at[i], v[i].x < 0 ? 1 : 0) << i;
  }
}

// Two cubes in one file that overlap: faces intersect. The strict rules refuse them; else the
// overlap is inside (winding number 2), where the parity of ray crossings would call it outside.
TEST(Meshes, TheOverlapOfASelfIntersectingMeshIsInside) {
  const fs::path d = temp_dir("mesh_overlap");
  std::ofstream off(d / "two_cubes.off");
  off << "OFF\n16 12 0\n";
  for (double shift : {0.0, 0.5})
    for (int k = 0; k < 8; ++k)
      off << (k & 1) + shift << " " << ((k >> 1) & 1) + 0.5 * shift << " " << ((k >> 2) & 1)
          << "\n";
  // Each cube's six faces as quads, outward (vertex k has x = bit 0, y = bit 1, z = bit 2).
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int base : {0, 8})
    for (const auto& q : quads)
      off << "4 " << q[0] + base << " " << q[1] + base << " " << q[2] + base << " " << q[3] + base
          << "\n";
  off.close();
  EXPECT_NE(check_mesh((d / "two_cubes.off").string(), {.strict = true})
                .problem.find("self-intersecting"),
            std::string::npos);
  const auto solid = make_mesh_solid((d / "two_cubes.off").string(), std::nullopt, Transform{});
  EXPECT_LT(solid->signed_distance({0.75, 0.5, 0.5}), 0);  // in both cubes
  EXPECT_LT(solid->signed_distance({0.2, 0.2, 0.5}), 0);   // in the first only
  EXPECT_LT(solid->signed_distance({1.3, 0.9, 0.5}), 0);   // in the second only
  EXPECT_GT(solid->signed_distance({1.3, 0.2, 0.5}), 0);   // in neither
  EXPECT_GT(solid->signed_distance({0.75, 0.5, 1.5}), 0);  // above both
  // Exactly, on a grid through the cubes' faces, edges and vertices and between them: the
  // number of cubes around each point under the symbolic rule.
  std::vector<Vec3> v;
  std::vector<Face> f;
  const std::vector<std::array<Vec3, 2>> cubes = {{Vec3{0, 0, 0}, Vec3{1, 1, 1}},
                                                  {Vec3{0.5, 0.25, 0}, Vec3{1.5, 1.25, 1}}};
  for (const auto& [lo, hi] : cubes) box(lo, hi, v, f);
  std::vector<Vec3> q;
  for (double x = -0.25; x <= 1.75; x += 0.25)
    for (double y = -0.25; y <= 1.5; y += 0.25)
      for (double z = -0.5; z <= 1.5; z += 0.25) q.push_back({x, y, z});
  const std::vector<int> w = winding_numbers(v, f, q);
  size_t overlap = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    EXPECT_EQ(w[i], boxes_winding(cubes, q[i])) << q[i].x << " " << q[i].y << " " << q[i].z;
    overlap += w[i] == 2;
  }
  EXPECT_EQ(overlap, 2u * 3 * 4);  // x in [0.5, 1), y in [0.25, 1), z in [0, 1)
}

namespace {

std::vector<Face> faces_of(const std::vector<Tri>& t) {
  std::vector<Face> f;
  for (const Tri& x : t) f.push_back({size_t(x[0]), size_t(x[1]), size_t(x[2])});
  return f;
}

std::vector<Triangle> triangles_of(const std::vector<Vec3>& v, const std::vector<Face>& f) {
  std::vector<Triangle> t;
  for (const Face& x : f) t.push_back({v[x[0]], v[x[1]], v[x[2]]});
  return t;
}

// Points on and next to a mesh's vertices, edges and faces: each vertex, points along each
// edge (its midpoint and at a third) and inside each face, and each of those moved by 1e-15
// to 1e-3 along the face's normal and along a random direction, either way.
std::vector<Vec3> points_on_and_near(const std::vector<Vec3>& v, const std::vector<Face>& f,
                                     Rng& rng) {
  std::vector<Vec3> q = v;
  auto direction = [&] {
    const Vec3 u{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    return u / norm(u);
  };
  for (const Face& x : f) {
    const Vec3 a = v[x[0]], b = v[x[1]], c = v[x[2]];
    const Vec3 n = cross(b - a, c - a) / norm(cross(b - a, c - a));
    const double u = rng.uniform(0, 0.5), w = rng.uniform(0, 0.5);
    for (const Vec3 p :
         {0.5 * (a + b), a + (b - a) / 3.0, (a + b + c) / 3, a + u * (b - a) + w * (c - a)}) {
      q.push_back(p);
      for (double s : {1e-15, 1e-12, 1e-9, 1e-6, 1e-3})
        for (double sign : {-1.0, 1.0}) {
          q.push_back(p + sign * s * n);
          q.push_back(p + sign * s * direction());
        }
    }
    for (double s : {1e-12, 1e-6}) q.push_back(a + s * direction());
  }
  return q;
}

}  // namespace

// The solids' fast winding number of a closed mesh is the exact crossing test (the reference,
// CGAL's AABB tree and predicates), point for point: on and next to the faces, edges and
// vertices of a sphere whose vertices lie on the axes and edges in the coordinate planes (the
// ray along +x runs through them), of the same sphere turned, of the unit cube (the ray in its
// faces' planes), on grids through their vertices' coordinates, anywhere in their boxes, and
// on CGAL's self-intersecting cow when data/ has it.
TEST(WindingNumber, OfAClosedMeshIsTheExactCrossingTestOnAndNearFacesEdgesAndVertices) {
  std::vector<std::pair<std::string, std::pair<std::vector<Vec3>, std::vector<Face>>>> meshes;
  {
    auto [v, t] = icosphere(0.6, 3);
    meshes.push_back({"sphere", {v, faces_of(t)}});
    const Transform turn{{0.01, 0.02, 0.03}, {17, 29, 41}, 1.0};
    for (Vec3& p : v) p = turn.apply(p);
    meshes.push_back({"turned sphere", {v, faces_of(t)}});
    std::vector<Vec3> bv;
    std::vector<Face> bf;
    box({0, 0, 0}, {1, 1, 1}, bv, bf);
    meshes.push_back({"cube", {bv, bf}});
  }
  if (const std::string cow = sample_mesh("cow"); !cow.empty()) {
    PolygonSoup soup;
    ASSERT_EQ(read_polygon_soup(cow, soup), "");
    std::vector<Face> f;
    for (const auto& p : soup.polygons) f.push_back({p[0], p[1], p[2]});
    meshes.push_back({"cow", {soup.points, f}});
  }
  const fs::path d = temp_dir("winding_closed");
  Rng rng(11);
  for (const auto& [name, mesh] : meshes) {
    const auto& [v, f] = mesh;
    std::vector<Vec3> q = points_on_and_near(v, f, rng);
    Vec3 lo = v[0], hi = v[0];
    for (const Vec3& p : v) lo = min(lo, p), hi = max(hi, p);
    std::vector<double> c;  // coordinates of vertices, and between them
    for (size_t i = 0; i < v.size() && c.size() < 24; i += 1 + v.size() / 8)
      for (int a = 0; a < 3; ++a) c.push_back(v[i][a]);
    c.push_back(0.5 * (lo.x + hi.x));
    for (double x : c)
      for (double y : c)
        for (double z : c) q.push_back({x, y, z});
    for (int k = 0; k < 5000; ++k)
      q.push_back({rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)});
    const std::vector<int> reference = winding_numbers(v, f, q);
    const WindingNumber w(triangles_of(v, f), {});
    std::ofstream(d / "mesh.off") << off(v, f);
    const auto solid = make_mesh_solid((d / "mesh.off").string(), std::nullopt, Transform{});
    size_t differ = 0, inside = 0;
    for (size_t i = 0; i < q.size(); ++i) {
      differ += w.crossings(q[i]) != reference[i];
      differ += solid->contains(q[i]) != (reference[i] >= 1);
      inside += reference[i] >= 1;
    }
    for (const Vec3 far : {Vec3{1e300, -1e300, 1e300}, Vec3{-1e300, 1e300, -1e300}})
      EXPECT_EQ(w.crossings(far), 0) << name;  // outside the grid (found by fuzz/fuzz_mesh.cpp)
    EXPECT_EQ(differ, 0u) << name << ", of " << q.size() << " points";
    EXPECT_GT(inside, q.size() / 5) << name;  // the points test both sides
    EXPECT_LT(inside, 4 * q.size() / 5) << name;
  }
}

// With holes, the winding number is the sum of the triangles' solid angles over 4 pi: the caps
// that close the holes make a closed chain whose crossings are its winding number, and the
// caps' solid angle is taken off again. A sphere with a 5% hole and a missing triangle,
// at points anywhere in its box, near the holes too.
TEST(WindingNumber, OfAMeshWithHolesIsTheSumOfItsSolidAngles) {
  auto [v, t] = icosphere(0.6, 3);
  std::vector<Face> f;
  for (const Face& x : faces_of(t))
    if ((v[x[0]].z + v[x[1]].z + v[x[2]].z) / 3 <= 0.9 * 0.6) f.push_back(x);
  f.erase(f.begin() + 7);
  std::vector<std::array<uint32_t, 3>> indices;
  for (const Face& x : f) indices.push_back({uint32_t(x[0]), uint32_t(x[1]), uint32_t(x[2])});
  const auto caps = hole_caps(v, indices);
  ASSERT_EQ(caps.size(), 2u);
  const std::vector<Triangle> triangles = triangles_of(v, f);
  const WindingNumber w(triangles, caps);
  EXPECT_FALSE(w.closed());
  Rng rng(5);
  size_t inside = 0, compared = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 p =
        k % 2 ? Vec3{rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7)}
              : Vec3{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0.4, 0.7)};
    double direct = 0, capped = 0;
    for (const Triangle& x : triangles) direct += triangle_winding(x[0], x[1], x[2], p);
    for (const auto& cap : caps)
      for (const Triangle& x : cap) capped += triangle_winding(x[0], x[1], x[2], p);
    // Soup and caps are closed: their solid angles add up to their crossings.
    EXPECT_NEAR(direct + capped, w.crossings(p), 1e-9) << p.x << " " << p.y << " " << p.z;
    EXPECT_NEAR(w(p), direct, 2e-4) << p.x << " " << p.y << " " << p.z;
    if (std::fabs(direct - 0.5) > 1e-6) {
      EXPECT_EQ(w.inside(p), direct > 0.5) << p.x << " " << p.y << " " << p.z << ": " << direct;
      ++compared;
      inside += direct > 0.5;
    }
  }
  EXPECT_GT(compared, 3900u);
  EXPECT_GT(inside, 500u);
}

namespace {

// Frame 0 of a scene of one mesh object at spacing h (default settings), as `ddmesh run` makes
// it, with how the object was sampled.
MaterialStats frame_zero(const std::string& path, double h, std::vector<ObjectSampling>* how) {
  const Scene s = parse_scene({{"spacing", h},
                               {"domain_margin", 0.3},
                               {"objects", {{{"shape", "mesh"}, {"path", path}, {"material", 1}}}}},
                              path);
  Simulation sim(initial_frame(s, 2, false, how), make_motion(s, path), make_locator("walk"), 2);
  return sim.measure().materials.at(1);
}

}  // namespace

// A closed mesh with one triangle removed, and with a hole of 5% of its area: each accepted with
// a warning that names the hole, its solid closed across the hole (the surface w = 1/2, here
// the plane of the hole's rim), sampled by darts into one closed surface of the closed mesh's
// Euler characteristic and within 1% of its volume (the 5% hole's flat cap takes 0.73% off).
TEST(Meshes, SmallHolesAreClosedByTheWindingNumberWithAWarning) {
  const fs::path d = temp_dir("mesh_holes");
  auto [v, t] = icosphere(0.6, 4);
  std::ofstream(d / "closed.off") << off(v, t);
  std::vector<Tri> one = t, hole;
  one.erase(one.begin() + 100);
  std::ofstream(d / "one.off") << off(v, one);
  for (const Tri& x : t)
    if ((v[x[0]].z + v[x[1]].z + v[x[2]].z) / 3 <= 0.9 * 0.6) hole.push_back(x);
  std::ofstream(d / "hole.off") << off(v, hole);
  const double h = 0.05;
  std::vector<ObjectSampling> how;
  const MaterialStats closed = frame_zero((d / "closed.off").string(), h, &how);
  for (const char* name : {"one", "hole"}) {
    const std::string path = (d / (std::string(name) + ".off")).string();
    const MeshReport r = check_mesh(path);
    ASSERT_TRUE(r.acceptable()) << r.problem;
    ASSERT_EQ(r.warnings.size(), 1u) << name;
    EXPECT_NE(r.warnings[0].find("not closed: edge"), std::string::npos) << r.warnings[0];
    EXPECT_NE(r.warnings[0].find("in 1 hole)"), std::string::npos) << r.warnings[0];
    EXPECT_EQ(r.holes, 1u);
    EXPECT_LT(r.ambiguous_share, 0.05) << name;
    EXPECT_TRUE(r.genus_known);
    EXPECT_EQ(r.genus, 0);
    const Result cli = run("check " + path);
    EXPECT_EQ(cli.code, 0) << cli.output;
    EXPECT_NE(cli.output.find("warning: not closed"), std::string::npos) << cli.output;
    const MaterialStats st = frame_zero(path, h, &how);
    EXPECT_FALSE(how.at(0).refined) << name << ": " << how[0].why;
    EXPECT_TRUE(st.manifold()) << name;
    EXPECT_EQ(st.components, 1) << name;
    EXPECT_EQ(st.euler_characteristic, 2) << name;
    EXPECT_NEAR(st.volume, closed.volume, 0.01 * closed.volume) << name;
  }
  EXPECT_FALSE(check_mesh((d / "hole.off").string(), {.strict = true}).acceptable());
}

// Half a sphere, no cap: its winding number is near 1/2 in much of the half ball it would
// bound. Refused, naming the place and the reason, by check and by run (exit 2, no output).
TEST(Meshes, AHemisphereShellIsRefused) {
  const fs::path d = temp_dir("mesh_hemisphere");
  auto [v, t] = icosphere(0.6, 3);
  std::vector<Tri> half;
  for (const Tri& x : t)
    if (v[x[0]].z + v[x[1]].z + v[x[2]].z <= 0) half.push_back(x);
  std::ofstream(d / "half.off") << off(v, half);
  const MeshReport r = check_mesh((d / "half.off").string());
  EXPECT_FALSE(r.acceptable());
  EXPECT_GT(r.ambiguous_share, kMaxAmbiguousShare);
  EXPECT_NE(r.problem.find("a hole is too large for its winding number"), std::string::npos)
      << r.problem;
  EXPECT_NE(r.problem.find("around ("), std::string::npos) << r.problem;
  const Result cli = run("check " + (d / "half.off").string());
  EXPECT_EQ(cli.code, 2) << cli.output;
  std::ofstream(d / "scene.json") << R"({"spacing": 0.05, "objects": [{"shape": "mesh",
    "path": "half.off", "material": 1}]})";
  const Result r2 = run("run " + (d / "scene.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r2.code, 2) << r2.output;
  EXPECT_NE(r2.output.find("objects[0]: "), std::string::npos) << r2.output;
  EXPECT_NE(r2.output.find("too large"), std::string::npos) << r2.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

// Two closed cubes in one file that overlap: one solid, the union (1 + 1 - 0.375), its
// overlapping parts named in a warning; refined, as the union's topology is not the mesh's to
// tell.
TEST(Meshes, TwoOverlappingCubesInOneFileAreOneSolidOfTheUnionsVolume) {
  std::vector<Vec3> v;
  std::vector<Face> f;
  box({0, 0, 0}, {1, 1, 1}, v, f);
  box({0.5, 0.25, 0}, {1.5, 1.25, 1}, v, f);
  const fs::path d = temp_dir("mesh_two_cubes");
  std::ofstream(d / "two_cubes.off") << off(v, f);
  const MeshReport r = check_mesh((d / "two_cubes.off").string());
  ASSERT_TRUE(r.acceptable()) << r.problem;
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("overlapping parts: faces"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(r.overlaps, r.self_intersections);
  std::vector<ObjectSampling> how;
  const MaterialStats st = frame_zero((d / "two_cubes.off").string(), 0.05, &how);
  EXPECT_TRUE(how.at(0).refined);
  EXPECT_NE(how[0].why.find("Euler characteristic is unknown"), std::string::npos) << how[0].why;
  EXPECT_TRUE(st.manifold());
  EXPECT_EQ(st.components, 1);
  EXPECT_EQ(st.euler_characteristic, 2);
  EXPECT_NEAR(st.volume, 1.625, 0.01 * 1.625);
}

// "sampling": "auto" (the default) keeps the darts where their surface is faithful and refines
// an object they break (a plate 0.03 thick at spacing 0.05), saying so and why on stderr and in
// run.json; "blue_noise" keeps the darts and warns.
TEST(Sampling, AutoRefinesAnObjectThatDartsBreakAndSaysWhy) {
  const fs::path d = temp_dir("auto_sampling");
  auto scene = [&](const std::string& sampling) {
    std::ofstream(d / "scene.json")
        << R"({"spacing": 0.05, "domain_margin": 0.2, "objects": [
      {"shape": "sphere", "radius": 0.3, "material": 1, "transform": {"translate": [0, 0, 1]}},
      {"shape": "box", "size": [1, 1, 0.03], "material": 2)" +
               (sampling.empty() ? "" : R"(, "sampling": ")" + sampling + "\"") + "}]}";
    return run("run " + (d / "scene.json").string() + " --frames 1 --quiet --force --out " +
               (d / "out").string());
  };
  const Result automatic = scene("");
  ASSERT_EQ(automatic.code, 0) << automatic.output;
  EXPECT_NE(automatic.output.find("objects[1] (material 2) sampled by Delaunay refinement: darts "
                                  "gave a surface that is not faithful: the surface has Euler "
                                  "characteristic"),
            std::string::npos)
      << automatic.output;
  EXPECT_EQ(automatic.output.find("warning"), std::string::npos) << automatic.output;
  const auto run_json = nlohmann::json::parse(std::ifstream(d / "out" / "run.json"));
  EXPECT_EQ(run_json.at("sampling").at(0).at("sampling"), "blue_noise");
  EXPECT_FALSE(run_json["sampling"][0].contains("why"));
  EXPECT_EQ(run_json["sampling"].at(1).at("sampling"), "delaunay_refinement");
  EXPECT_NE(run_json["sampling"][1].at("why").get<std::string>().find("not faithful"),
            std::string::npos);
  std::string line;
  std::getline(std::ifstream(d / "out" / "metrics.jsonl") >> std::ws, line);
  const auto plate = nlohmann::json::parse(line).at("materials").at("2");
  EXPECT_TRUE(plate.at("closed").get<bool>());
  EXPECT_EQ(plate.at("components"), 1);
  EXPECT_EQ(plate.at("euler_characteristic"), 2);
  EXPECT_EQ(plate.at("pinched_vertices"), 0);
  const Result darts = scene("blue_noise");
  ASSERT_EQ(darts.code, 0) << darts.output;
  EXPECT_EQ(darts.output.find("sampled by Delaunay refinement"), std::string::npos) << darts.output;
  EXPECT_NE(darts.output.find("warning: material 2: the initial surface"), std::string::npos)
      << darts.output;
}

// Points of no face, a face that names a vertex twice in a row, and one that comes back to a
// vertex (0 1 2 1, which CGAL's orientation of soups would loop on): checked, never a hang or
// a crash.
TEST(Meshes, StrayPointsAndFacesThatRepeatAVertexAreTakenInStride) {
  const fs::path d = temp_dir("mesh_stray");
  const std::string tet = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  std::ofstream(d / "stray.off") << "OFF\n5 4 0\n" + tet +
                                        "5 5 5\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  std::ofstream(d / "twice.off") << "OFF\n4 4 0\n" + tet + "3 0 2 1\n3 0 1 3\n3 0 3 2\n4 1 2 2 3\n";
  std::ofstream(d / "back.off") << "OFF\n4 4 0\n" + tet + "3 0 2 1\n3 0 1 3\n3 0 3 2\n4 1 2 3 2\n";
  const MeshReport stray = check_mesh((d / "stray.off").string(), {.strict = true});
  EXPECT_TRUE(stray.acceptable()) << stray.problem;
  EXPECT_NEAR(stray.volume, 1.0 / 6, 1e-12);
  EXPECT_EQ(stray.hi.x, 1.0);  // the stray point is not the mesh's
  const MeshReport twice = check_mesh((d / "twice.off").string());
  EXPECT_TRUE(twice.acceptable()) << twice.problem;
  EXPECT_TRUE(twice.closed);
  EXPECT_NEAR(twice.volume, 1.0 / 6, 1e-12);
  EXPECT_FALSE(check_mesh((d / "twice.off").string(), {.strict = true}).acceptable());
  // 1 2 3 2 is the triangles 1 2 3 and 1 3 2, whose edge 1 2 has three faces; CGAL orients
  // the soup consistently (1 3 2 turned), which leaves the tetrahedron and a doubled face.
  const MeshReport back = check_mesh((d / "back.off").string());
  EXPECT_TRUE(back.acceptable()) << back.problem;
  EXPECT_NEAR(back.volume, 1.0 / 6, 1e-12);
  ASSERT_FALSE(back.warnings.empty());
  EXPECT_NE(back.warnings[0].find("not closed: its faces use edges more often one way"),
            std::string::npos)
      << back.warnings[0];
  EXPECT_FALSE(check_mesh((d / "back.off").string(), {.strict = true}).acceptable());
}
