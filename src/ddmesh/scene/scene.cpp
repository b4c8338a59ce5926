#include "ddmesh/scene/scene.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "ddmesh/core/error.hpp"
#include "ddmesh/io/json_reader.hpp"
#include "ddmesh/scene/air_lattice.hpp"
#include "ddmesh/shapes/mesh_solid.hpp"

namespace ddmesh {

namespace {

// Default colors by material id, for objects without a "color".
std::array<double, 3> palette(Label material) {
  static const std::array<double, 3> colors[] = {{0.85, 0.55, 0.30}, {0.30, 0.55, 0.85},
                                                 {0.45, 0.75, 0.35}, {0.80, 0.35, 0.40},
                                                 {0.65, 0.50, 0.80}, {0.85, 0.80, 0.35}};
  return colors[(material - 1) % 6];
}

Transform parse_transform(const JsonReader& obj) {
  if (!obj.has("transform")) return {};
  const JsonReader t = obj.child("transform");
  t.only_keys({"translate", "rotate_deg", "scale"});
  return {t.vec3("translate", {}), t.vec3("rotate_deg", {}), t.positive("scale", 1.0)};
}

// The keys of every object, whatever its shape.
constexpr std::initializer_list<const char*> kObjectKeys = {"shape",     "material",   "color",
                                                            "transform", "durability", "sampling"};

// The shapes an object may have, for messages.
constexpr const char* kShapes = "sphere, slotted_sphere, box, torus, capsule, y, gear, mesh";

// Zalesak's slotted sphere of an object's keys.
std::unique_ptr<Solid> parse_slotted_sphere(const JsonReader& obj, const Transform& transform) {
  obj.only_keys(kObjectKeys, {"radius", "slot_width", "slot_depth"});
  const double r = obj.positive("radius"), w = obj.positive("slot_width", 1.0 / 3.0 * r);
  const double depth = obj.positive("slot_depth", 5.0 / 3.0 * r);
  if (!(w < 2 * r)) obj.fail("slot_width", "must be smaller than the sphere's diameter");
  if (!(depth < 2 * r)) obj.fail("slot_depth", "must be smaller than the sphere's diameter");
  const double b = depth - r;
  if (!(0.25 * w * w + b * b < r * r))
    obj.fail("slot_depth", "the slot's inner edges must lie inside the sphere");
  return make_slotted_sphere(r, w, depth, transform);
}

// A mesh object's solid and the warnings about its file, from its keys.
void parse_mesh_object(const JsonReader& obj, const std::string& base_dir,
                       const Transform& transform, SceneObject& out) {
  obj.only_keys(kObjectKeys, {"path", "fit", "strict", "allow_self_intersections"});
  std::string path = obj.string("path", "");
  if (path.empty()) obj.fail("path", "missing (a mesh file: OFF, OBJ, STL or PLY)");
  if (!base_dir.empty() && std::filesystem::path(path).is_relative())
    path = (std::filesystem::path(base_dir) / path).string();
  std::optional<double> fit;
  if (obj.has("fit")) fit = obj.positive("fit");
  MeshRules rules;
  for (const auto& [key, value] : {std::pair{"strict", &rules.strict},
                                   {"allow_self_intersections", &rules.allow_self_intersections}})
    if (obj.has(key)) {
      if (!obj.at(key).is_boolean()) obj.fail(key, "must be true or false");
      *value = obj.at(key).get<bool>();
    }
  MeshReport report;
  try {
    out.solid = make_mesh_solid(path, fit, transform, rules, &report);
  } catch (const InputError& e) {
    throw InputError(obj.where() + ": " + e.what());
  }
  for (const std::string& w : report.warnings) out.warnings.push_back(obj.where() + ": " + w);
}

SceneObject parse_object(const JsonReader& obj, const std::string& base_dir) {
  SceneObject out;
  const std::string shape = obj.string("shape", "");
  const Transform transform = parse_transform(obj);
  if (shape == "sphere") {
    obj.only_keys(kObjectKeys, {"radius"});
    out.solid = make_sphere(obj.positive("radius"), transform);
  } else if (shape == "box") {
    obj.only_keys(kObjectKeys, {"size"});
    const Vec3 size = obj.vec3("size", {1, 1, 1});
    if (!(size.x > 0 && size.y > 0 && size.z > 0)) obj.fail("size", "must be positive");
    out.solid = make_box(size, transform);
  } else if (shape == "slotted_sphere") {
    out.solid = parse_slotted_sphere(obj, transform);
  } else if (shape == "torus") {
    obj.only_keys(kObjectKeys, {"major_radius", "minor_radius"});
    const double R = obj.positive("major_radius"), r = obj.positive("minor_radius");
    if (!(r < R)) obj.fail("minor_radius", "must be smaller than major_radius");
    out.solid = make_torus(R, r, transform);
  } else if (shape == "capsule") {
    obj.only_keys(kObjectKeys, {"length", "radius"});
    out.solid = make_capsule(obj.positive("length"), obj.positive("radius"), transform);
  } else if (shape == "y") {
    obj.only_keys(kObjectKeys, {"arm_length", "radius", "blend"});
    const double arm = obj.positive("arm_length", 1.0), r = obj.positive("radius", 0.25);
    const double blend = obj.positive("blend", 0.4 * r);
    if (!(r < arm)) obj.fail("radius", "must be smaller than arm_length");
    if (!(blend < r)) obj.fail("blend", "must be smaller than radius");
    out.solid = make_y(arm, r, blend, transform);
  } else if (shape == "gear") {
    obj.only_keys(kObjectKeys, {"teeth", "root_radius", "tip_radius", "hole_radius", "thickness"});
    const int teeth = int(obj.integer("teeth", 12, 3, 1000));
    const double root = obj.positive("root_radius", 0.8), tip = obj.positive("tip_radius", 1.0);
    const double hole = obj.positive("hole_radius", 0.25), thick = obj.positive("thickness", 0.3);
    if (!(root < tip)) obj.fail("root_radius", "must be smaller than tip_radius");
    if (!(hole < root)) obj.fail("hole_radius", "must be smaller than root_radius");
    out.solid = make_gear(teeth, root, tip, hole, thick, transform);
  } else if (shape == "mesh") {
    parse_mesh_object(obj, base_dir, transform, out);
  } else if (!obj.has("shape")) {
    obj.fail("shape", std::string("missing (one of: ") + kShapes + ")");
  } else {
    obj.fail("shape", "unknown shape '" + shape + "' (known: " + kShapes + ")");
  }
  const std::string sampling = obj.string("sampling", "auto");
  if (sampling == "auto")
    out.sampling = Sampling::kAuto;
  else if (sampling == "blue_noise")
    out.sampling = Sampling::kBlueNoise;
  else if (sampling == "delaunay_refinement")
    out.sampling = Sampling::kDelaunayRefinement;
  else
    obj.fail("sampling",
             "unknown sampling '" + sampling + "' (known: auto, blue_noise, delaunay_refinement)");
  out.material = Label(obj.integer("material", 1, 1 << 20));
  out.durability = obj.positive("durability", 1.0);
  out.color = palette(out.material);
  if (obj.has("color")) {
    const Vec3 c = obj.vec3("color", {});
    for (int i = 0; i < 3; ++i) {
      if (c[i] < 0 || c[i] > 1) obj.fail("color", "components must be in [0, 1]");
      out.color[i] = c[i];
    }
  }
  return out;
}

// The "domain" box, min below max on every axis, that no object lies entirely outside.
std::array<Vec3, 2> parse_domain(const JsonReader& d, const std::vector<SceneObject>& objects,
                                 const std::string& origin) {
  d.only_keys({"min", "max"});
  const Vec3 lo = d.vec3("min", {}), hi = d.vec3("max", {});
  if (!d.has("min") || !d.has("max")) d.fail(d.has("min") ? "max" : "min", "missing");
  if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z))
    d.fail("max", "must be greater than min on every axis");
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto [a, b] = objects[i].solid->bounding_box();
    if (a.x > hi.x || a.y > hi.y || a.z > hi.z || b.x < lo.x || b.y < lo.y || b.z < lo.z)
      throw InputError(origin + ": objects[" + std::to_string(i) +
                       "]: lies entirely outside the domain");
  }
  return {lo, hi};
}

// About how many air lattice points the scene has at spacing h.
double lattice_points(const Scene& s, double h) {
  if (s.graded_air) return graded_lattice_points(s, h);
  const auto [lo, hi] = s.domain_box();
  double lattice = 1;
  for (int i = 0; i < 3; ++i) lattice *= (hi[i] - lo[i]) / (s.lattice_spacing * h) + 1;
  return lattice;
}

// A count for a message: whole below a billion, else as 2.8e+15 (llround would overflow).
std::string about(double x) {
  if (x < 1e9) return std::to_string(std::llround(x));
  std::ostringstream out;
  out << std::setprecision(2) << x;
  return out.str();
}

// Refuses a scene whose spacing is too coarse for an object, or whose first frame would not
// fit in memory, before anything is allocated.
void check_size(const Scene& s, const std::string& origin) {
  // Too coarse: an object of fewer than 8 surface samples (one each ~1.6 h^2) has no shape.
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const Solid& solid = *s.objects[i].solid;
    if (solid.area() / (1.6 * s.spacing * s.spacing) >= 8) continue;
    const auto [lo, hi] = solid.bounding_box();
    const double side = std::min({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    std::ostringstream msg;
    msg << origin << ": spacing " << s.spacing << " is too coarse for objects[" << i << "], about "
        << side << " across at its thinnest: it would get fewer than 8 surface"
        << " points; use a spacing of at most " << side / 10 << " (a tenth of that)";
    throw InputError(msg.str());
  }
  double surface = 0;
  for (const auto& o : s.objects) surface += o.solid->area() / (s.spacing * s.spacing);
  const double points = surface + lattice_points(s, s.spacing);
  // About 6.5 cells a point; two frames of cells, labels, queries and the grid: ~1 KB a point.
  const double bytes = points * 1024;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  const double budget = pages > 0 && page > 0 ? 0.8 * double(pages) * double(page) : 1e10;
  if (points > 2e9 || bytes > budget) {
    std::ostringstream msg;
    msg << origin << ": spacing " << s.spacing << " asks for about " << about(points) << " points ("
        << about(bytes / (1 << 30))
        << " GiB), more than this machine's memory allows; use a larger spacing";
    throw InputError(msg.str());
  }
}

}  // namespace

double spacing_for_target_cells(const Scene& scene, double cells) {
  // Measured on this kind of mesh: a surface sample takes ~1.6 h^2 of area, and Delaunay
  // makes ~6.7 cells a point.
  double area = 0;
  for (const auto& o : scene.objects) area += o.solid->area();
  auto estimate = [&](double h) { return 6.7 * (area / (1.6 * h * h) + lattice_points(scene, h)); };
  double a = 1e-6, b = 1e3;  // bisect on log h: estimate() decreases with h
  for (int i = 0; i < 100; ++i) {
    const double m = std::sqrt(a * b);
    (estimate(m) > cells ? a : b) = m;
  }
  return std::sqrt(a * b);
}

std::array<Vec3, 2> Scene::domain_box() const {
  if (domain) return *domain;
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi = -lo;
  for (const auto& o : objects) {
    const auto [a, b] = o.solid->bounding_box();
    lo = min(lo, a);
    hi = max(hi, b);
  }
  const Vec3 margin{domain_margin, domain_margin, domain_margin};
  return {lo - margin, hi + margin};
}

std::array<double, 3> Scene::material_color(Label material) const {
  for (const auto& o : objects)
    if (o.material == material) return o.color;
  return palette(material);
}

// "view": {"azimuth": degrees, "elevation": degrees, "up": "z" | "y", "size": [W, H]}: the
// PNG pictures' camera and size (and the Blender scene's, which takes run.json's camera).
namespace {

// "resample": {...}: the resampling's settings (ResampleSettings).
void parse_resample(const JsonReader& q, ResampleSettings& s) {
  q.only_keys({"split_above", "merge_below", "floater_distance", "split_at", "min_piece_faces"});
  s.min_piece_faces = int(q.integer("min_piece_faces", s.min_piece_faces, 0, 1000000));
  const std::string at = q.string("split_at", "curve");
  if (at != "curve" && at != "midpoint")
    q.fail("split_at", "unknown '" + at + "' (known: curve, midpoint)");
  s.split_on_curve = at == "curve";
  s.split_above = q.positive("split_above", s.split_above);
  s.merge_below = q.positive("merge_below", s.merge_below);
  s.floater_distance = q.positive("floater_distance", s.floater_distance);
  // Points would churn: a split edge's halves merged back. Blame the key the user set.
  const auto number = [](double x) {
    std::ostringstream o;
    o << x;
    return o.str();
  };
  if (!(2 * s.merge_below < s.split_above)) {
    if (q.has("merge_below"))
      q.fail("merge_below", "must be less than half of split_above (" + number(s.split_above) +
                                "), or points would churn");
    q.fail("split_above", "must be more than twice merge_below (" + number(s.merge_below) +
                              ", its default), or points would churn");
  }
}

void parse_view(const JsonReader& r, Scene& s) {
  r.only_keys({"azimuth", "elevation", "up", "size"});
  s.view.default_direction = !r.has("azimuth") && !r.has("elevation") && !r.has("up");
  s.view.azimuth = r.number("azimuth", -55.5);
  s.view.elevation = r.number("elevation", 25);
  if (!(std::fabs(s.view.elevation) <= 89)) r.fail("elevation", "must be from -89 to 89 degrees");
  const std::string up = r.string("up", "z");
  if (up != "z" && up != "y") r.fail("up", "must be \"z\" or \"y\"");
  s.view.up = up[0];
  if (r.has("size")) {
    const auto& size = r.at("size");
    const bool ok = size.is_array() && size.size() == 2 && size[0].is_number_integer() &&
                    size[1].is_number_integer() && size[0].get<int64_t>() >= 16 &&
                    size[1].get<int64_t>() >= 16 && size[0].get<int64_t>() <= 8192 &&
                    size[1].get<int64_t>() <= 8192;
    if (!ok) r.fail("size", "must be [width, height], whole pixels from 16 to 8192");
    s.picture_width = int(size[0].get<int64_t>()), s.picture_height = int(size[1].get<int64_t>());
  }
}

}  // namespace

Scene parse_scene(const nlohmann::json& json, const std::string& origin,
                  const std::string& base_dir) {
  const JsonReader r(json, origin);
  r.only_keys({"name", "spacing", "target_cells", "domain_margin", "domain", "lattice_spacing",
               "interior_lattice", "air", "frames", "seed", "objects", "motion", "resample",
               "checkpoint_every", "remesh", "frame_rate", "view"});
  Scene s;
  s.source = json;
  s.base_dir = base_dir;
  s.name = r.string("name", s.name);
  if (s.name.empty() || s.name.find('/') != std::string::npos || s.name == "." || s.name == "..")
    r.fail("name", "must be a non-empty file name without '/'");
  if (r.has("spacing") == r.has("target_cells"))
    r.fail("spacing", r.has("spacing") ? "give spacing or target_cells, not both"
                                       : "missing (or give target_cells)");
  if (r.has("spacing")) s.spacing = r.positive("spacing");
  s.domain_margin = r.number("domain_margin", s.domain_margin);
  if (s.domain_margin < 0) r.fail("domain_margin", "must not be negative");
  s.lattice_spacing = r.positive("lattice_spacing", s.lattice_spacing);
  if (s.lattice_spacing < 1) r.fail("lattice_spacing", "must be at least 1 (in units of spacing)");
  if (r.has("interior_lattice")) {
    if (!r.at("interior_lattice").is_boolean()) r.fail("interior_lattice", "must be true or false");
    s.interior_lattice = r.at("interior_lattice").get<bool>();
  }
  const std::string air = r.string("air", s.graded_air ? "graded" : "uniform");
  if (air != "graded" && air != "uniform") r.fail("air", "must be \"graded\" or \"uniform\"");
  s.graded_air = air == "graded";
  s.frames = int(r.integer("frames", s.frames, 1, 1000000));
  s.checkpoint_every = int(r.integer("checkpoint_every", s.checkpoint_every, 0, 1000000));
  s.frame_rate = r.positive("frame_rate", s.frame_rate);
  if (r.has("view")) {
    if (!r.at("view").is_object()) r.fail("view", "must be an object");
    parse_view(r.child("view"), s);
  }
  s.remesh = r.string("remesh", s.remesh);
  if (s.remesh != "local" && s.remesh != "rebuild")
    r.fail("remesh", "must be \"local\" or \"rebuild\"");
  s.seed = uint64_t(r.integer("seed", int64_t(s.seed), 0, INT64_MAX));
  const auto& objects = r.at("objects");
  if (!objects.is_array() || objects.empty())
    r.fail("objects", "must be a non-empty array of objects");
  for (size_t i = 0; i < objects.size(); ++i)
    s.objects.push_back(parse_object(
        JsonReader(objects[i], origin + ": objects[" + std::to_string(i) + "]"), base_dir));
  if (r.has("domain")) s.domain = parse_domain(r.child("domain"), s.objects, origin);
  if (r.has("target_cells")) {
    const double cells = r.positive("target_cells");
    if (cells < 100 || cells > 2e9) r.fail("target_cells", "must be in [100, 2e9]");
    s.spacing = spacing_for_target_cells(s, cells);
  }
  if (r.has("resample")) {
    if (r.at("resample").is_boolean())
      s.resample.surface = r.at("resample").get<bool>();
    else
      parse_resample(r.child("resample"), s.resample);
  }
  s.motion = json.contains("motion") ? json.at("motion") : nlohmann::json{{"type", "rigid"}};
  check_size(s, origin);
  return s;
}

Scene load_scene(const std::string& file_or_name) {
  namespace fs = std::filesystem;
  std::string text, origin = file_or_name, base_dir;
  std::error_code ec;
  const std::string* builtin = nullptr;
  for (const auto& [name, json] : builtin_scenes())
    if (name == file_or_name) builtin = &json;
  if (fs::is_regular_file(file_or_name, ec) || (!builtin && fs::exists(file_or_name, ec))) {
    if (fs::is_directory(file_or_name, ec))
      throw InputError(file_or_name + ": is a directory, not a scene file");
    base_dir = fs::path(file_or_name).parent_path().string();
    std::ifstream in(file_or_name, std::ios::binary);
    if (!in) throw InputError(file_or_name + ": cannot be read");
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  } else if (builtin) {
    text = *builtin;
    origin = "built-in scene " + file_or_name;
    base_dir = DDMESH_SCENES_DIR;  // its meshes are found where its file was compiled from
  } else {
    throw InputError(file_or_name +
                     ": no such scene file or built-in scene (`ddmesh scenes` lists them)");
  }
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(origin + ": the scene file is empty");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(origin + ": not valid JSON: " + e.what());
  }
  try {
    return parse_scene(json, origin, base_dir);
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (builtin && what.find("no such mesh file") != std::string::npos)
      throw InputError(what + " (CGAL's sample meshes: scripts/setup.sh --data puts them there)");
    throw;
  }
}

}  // namespace ddmesh
