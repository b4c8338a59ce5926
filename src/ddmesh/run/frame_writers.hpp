// ddmesh: a run's files for each written frame, one writer per format.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/io/ply.hpp"
#include "ddmesh/io/png.hpp"
#include "ddmesh/scene/scene.hpp"
#include "ddmesh/surface/extraction.hpp"

namespace ddmesh {

// All materials' surfaces in one mesh; a vertex on several surfaces is repeated, colored by
// the object that made it when that object is of the surface's material, magenta when it is
// shared (thesis Figure 25), else the material's color. Every vertex carries its normal on
// that surface, its point's id and its velocity: (position - previous[v]) * scene.frame_rate,
// with `previous` the positions of the frame's points in the frame before (none: 0).
ColoredTriangleMesh surface_mesh(const Scene& scene, const Frame& frame,
                                 const std::vector<MaterialSurface>& surfaces,
                                 const std::vector<Vec3>& previous);

// A cut-away view of a frame: the material cells whose centroid lies behind the plane
// through `origin` with normal `toward_eye`, as the faces that bound them, one triangle each
// (its own three vertices). cut[f] is 1 for a face on the cut (towards a material cell in
// front of the plane), 0 for a face of the surface; render() outlines the cut faces, so the
// tetrahedra show.
struct Cutaway {
  ColoredTriangleMesh mesh;
  std::vector<uint8_t> cut;
};
Cutaway cutaway_mesh(const Scene& scene, const Frame& frame, Vec3 origin, Vec3 toward_eye);

// What a viewer of a run needs besides its frames (run.json's "view", read by
// scripts/blender_import.py): {"domain": {"min": [x, y, z], "max": [x, y, z]}, "materials":
// {"1": [r, g, b], ...} (each object material's color, in [0, 1]), "camera": {"center",
// "right", "up", "forward" (unit vectors, forward from the eye into the scene), "half_width",
// "half_height" (the orthographic view's half extents, scene units), "width", "height"
// (pixels)}}: the PNG pictures' camera.
nlohmann::json view_json(const Scene& scene, const Camera& camera);

// The formats a run writes for a frame.
struct FrameFormats {
  bool ply = true, obj = false, vtu = false, png = false, vdb = false;
  bool cutaway = false;  // PNG pictures cut open (cutaway_mesh) by a vertical plane facing the eye
  int png_width = 0, png_height = 0;  // the PNG pictures' size; 0: the scene's (its "view")
};

// The formats' names, in this order: ply, obj, vtu, png, vdb.
const std::vector<std::string>& format_names();
// The names of the formats that are on.
std::vector<std::string> names_of(const FrameFormats& formats);
// The formats named (cutaway off); throws InputError on a name not in format_names().
FrameFormats formats_named(const std::vector<std::string>& names);

// File name of a frame: frame_NNNNN.EXT.
std::string frame_file(int frame, const char* extension);

// Writes a frame's files into a run folder, atomically: DIR/frames/frame_NNNNN.ply (.obj,
// .vtu, with DIR/series.pvd listing every VTU written; .vdb, each material's surface as a
// level set named material_N, voxels of h / 2, 3 voxels each side: encode_vdb_level_sets)
// and DIR/png/frame_NNNNN.png, seen by a camera fixed for the run that frames the domain.
class FrameWriters {
 public:
  // `series`: the VTU frames already written (a resumed run's), as (frame, relative path).
  FrameWriters(const Scene& scene, std::filesystem::path dir, FrameFormats formats,
               std::vector<std::pair<int, std::string>> series = {});

  void write(int index, const Frame& frame, const std::vector<MaterialSurface>& surfaces,
             const std::vector<Vec3>& previous);

  // The camera of the PNG pictures (framing the scene's domain), used or not.
  const Camera& camera() const { return camera_; }

 private:
  void write_png(int index, const Frame& frame, const ColoredTriangleMesh& surfaces) const;
  void write_vtu(int index, const Frame& frame, const std::vector<Vec3>& previous);
  void write_vdb(int index, const Frame& frame, const std::vector<MaterialSurface>& surfaces) const;

  const Scene& scene_;
  std::filesystem::path dir_;
  FrameFormats formats_;
  Camera camera_;
  std::vector<std::pair<int, std::string>> series_;
};

}  // namespace ddmesh
