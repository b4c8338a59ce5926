#include "ddmesh/run/frame_writers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ddmesh/core/error.hpp"
#include "ddmesh/io/atomic_file.hpp"
#include "ddmesh/io/vdb.hpp"
#include "ddmesh/io/vtu.hpp"

namespace ddmesh {

namespace {

std::array<uint8_t, 3> to_rgb8(const std::array<double, 3>& c) {
  std::array<uint8_t, 3> out;
  for (int i = 0; i < 3; ++i) out[i] = uint8_t(std::clamp(c[i], 0.0, 1.0) * 255.0 + 0.5);
  return out;
}

// The color of point v drawn on a face of `material`: its object's color when that object is
// of the material, magenta when it is shared, else the material's.
std::array<uint8_t, 3> vertex_color(const Scene& scene, const PointSet& points, uint32_t v,
                                    Label material) {
  if (points.flags[v] & kShared) return {255, 0, 255};
  const int32_t o = points.object[v];
  const bool own = o >= 0 && scene.objects[o].material == material;
  return to_rgb8(own ? scene.objects[o].color : scene.material_color(material));
}

}  // namespace

ColoredTriangleMesh surface_mesh(const Scene& scene, const Frame& frame,
                                 const std::vector<MaterialSurface>& surfaces,
                                 const std::vector<Vec3>& previous) {
  ColoredTriangleMesh out;
  const auto& p = frame.points;
  for (const MaterialSurface& s : surfaces) {
    const uint32_t base = uint32_t(out.vertices.size());
    const std::vector<Vec3> normals = vertex_normals(s, p.positions);
    out.normals.insert(out.normals.end(), normals.begin(), normals.end());
    for (uint32_t v : s.vertices) {
      out.vertices.push_back(p.positions[v]);
      out.colors.push_back(vertex_color(scene, p, v, s.material));
      out.ids.push_back(p.ids[v]);
      // Velocity: the displacement since the previous frame over the frame's time.
      out.velocities.push_back(
          previous.empty() ? Vec3{} : scene.frame_rate * (p.positions[v] - previous[v]));
    }
    for (const auto& f : s.faces) {
      out.faces.push_back({base + f[0], base + f[1], base + f[2]});
      out.materials.push_back(s.material);
    }
  }
  return out;
}

Cutaway cutaway_mesh(const Scene& scene, const Frame& frame, Vec3 origin, Vec3 toward_eye) {
  const auto& cells = frame.mesh.cells;
  const auto& labels = frame.mesh.labels;
  const auto& pos = frame.points.positions;
  auto kept = [&](int32_t c) {
    if (c < 0 || labels[c] == kAir) return false;
    const auto& t = cells[c];
    const Vec3 centroid = 0.25 * (pos[t[0]] + pos[t[1]] + pos[t[2]] + pos[t[3]]);
    return dot(centroid - origin, toward_eye) < 0;
  };
  Cutaway out;
  for (size_t c = 0; c < cells.size(); ++c) {
    if (!kept(int32_t(c))) continue;
    for (int i = 0; i < 4; ++i) {
      const int32_t n = frame.mesh.neighbors[c][i];
      if (kept(n)) continue;
      const uint32_t base = uint32_t(out.mesh.vertices.size());
      for (int k = 1; k < 4; ++k) {
        const uint32_t v = cells[c][(i + k) % 4];
        out.mesh.vertices.push_back(pos[v]);
        out.mesh.colors.push_back(vertex_color(scene, frame.points, v, labels[c]));
      }
      out.mesh.faces.push_back({base, base + 1, base + 2});
      out.mesh.materials.push_back(labels[c]);
      out.cut.push_back(n >= 0 && labels[n] != kAir);  // towards a material cell: on the cut
    }
  }
  return out;
}

nlohmann::json view_json(const Scene& scene, const Camera& camera) {
  auto vec = [](Vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); };
  const auto [lo, hi] = scene.domain_box();
  nlohmann::json materials = nlohmann::json::object();
  for (const SceneObject& o : scene.objects)
    materials[std::to_string(o.material)] = scene.material_color(o.material);
  return {{"domain", {{"min", vec(lo)}, {"max", vec(hi)}}},
          {"materials", materials},
          {"camera",
           {{"center", vec(camera.center)},
            {"right", vec(camera.right)},
            {"up", vec(camera.up)},
            {"forward", vec(camera.forward)},
            {"half_width", camera.half_width},
            {"half_height", camera.half_height},
            {"width", camera.width},
            {"height", camera.height}}}};
}

const std::vector<std::string>& format_names() {
  static const std::vector<std::string> names{"ply", "obj", "vtu", "png", "vdb"};
  return names;
}

namespace {

// The flag of each format, in format_names()' order.
std::array<bool*, 5> flags_of(FrameFormats& f) { return {&f.ply, &f.obj, &f.vtu, &f.png, &f.vdb}; }

}  // namespace

std::vector<std::string> names_of(const FrameFormats& formats) {
  FrameFormats f = formats;
  std::vector<std::string> out;
  const auto flags = flags_of(f);
  for (size_t i = 0; i < flags.size(); ++i)
    if (*flags[i]) out.push_back(format_names()[i]);
  return out;
}

FrameFormats formats_named(const std::vector<std::string>& names) {
  FrameFormats f;
  const auto flags = flags_of(f);
  for (bool* on : flags) *on = false;
  for (const std::string& name : names) {
    const auto& known = format_names();
    const auto it = std::find(known.begin(), known.end(), name);
    if (it == known.end())
      throw InputError("unknown format '" + name + "' (known: ply, obj, vtu, png, vdb)");
    *flags[size_t(it - known.begin())] = true;
  }
  return f;
}

std::string frame_file(int frame, const char* extension) {
  char name[40];
  std::snprintf(name, sizeof name, "frame_%05d.%s", frame, extension);
  return name;
}

FrameWriters::FrameWriters(const Scene& scene, std::filesystem::path dir, FrameFormats formats,
                           std::vector<std::pair<int, std::string>> series)
    : scene_(scene),
      dir_(std::move(dir)),
      formats_(formats),
      camera_(Camera::framing(
          scene.domain_box(), formats.png_width > 0 ? formats.png_width : scene.picture_width,
          formats.png_height > 0 ? formats.png_height : scene.picture_height, scene.view)),
      series_(std::move(series)) {
  if (formats_.png) std::filesystem::create_directories(dir_ / "png");
}

void FrameWriters::write(int index, const Frame& frame,
                         const std::vector<MaterialSurface>& surfaces,
                         const std::vector<Vec3>& previous) {
  const ColoredTriangleMesh mesh = surface_mesh(scene_, frame, surfaces, previous);
  const std::string comment = "ddmesh " + scene_.name + " frame " + std::to_string(index);
  if (formats_.ply) write_ply((dir_ / "frames" / frame_file(index, "ply")).string(), mesh, comment);
  if (formats_.obj)
    write_file_atomic((dir_ / "frames" / frame_file(index, "obj")).string(),
                      encode_obj(mesh, comment));
  if (formats_.png) write_png(index, frame, mesh);
  if (formats_.vtu) write_vtu(index, frame, previous);
  if (formats_.vdb) write_vdb(index, frame, surfaces);
}

void FrameWriters::write_vdb(int index, const Frame& frame,
                             const std::vector<MaterialSurface>& surfaces) const {
  std::vector<LevelSetMesh> meshes;
  for (const MaterialSurface& s : surfaces) {
    LevelSetMesh m{"material_" + std::to_string(s.material), {}, s.faces};
    for (uint32_t v : s.vertices) m.vertices.push_back(frame.points.positions[v]);
    meshes.push_back(std::move(m));
  }
  write_file_atomic((dir_ / "frames" / frame_file(index, "vdb")).string(),
                    encode_vdb_level_sets(meshes, 0.5 * scene_.spacing, 3));
}

void FrameWriters::write_png(int index, const Frame& frame,
                             const ColoredTriangleMesh& surfaces) const {
  std::vector<uint8_t> picture;
  if (formats_.cutaway) {
    const Vec3 eye = -1.0 * camera_.forward;
    const Cutaway view = cutaway_mesh(scene_, frame, camera_.center,
                                      Vec3{eye.x, eye.y, 0} / std::hypot(eye.x, eye.y));
    picture = render(view.mesh, camera_, view.cut);
  } else {
    picture = render(surfaces, camera_);
  }
  write_file_atomic((dir_ / "png" / frame_file(index, "png")).string(),
                    encode_png(picture, camera_.width, camera_.height));
}

void FrameWriters::write_vtu(int index, const Frame& frame, const std::vector<Vec3>& previous) {
  const std::string name = frame_file(index, "vtu");
  write_file_atomic((dir_ / "frames" / name).string(),
                    encode_vtu(frame, previous, scene_.frame_rate));
  series_.emplace_back(index, "frames/" + name);
  write_file_atomic((dir_ / "series.pvd").string(), encode_pvd(series_));
}

}  // namespace ddmesh
