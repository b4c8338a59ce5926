// ddmesh: a scene: the objects, the sampling settings and the motion, read from JSON.
#pragma once

#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/io/png.hpp"
#include "ddmesh/shapes/solid.hpp"

namespace ddmesh {

// How an object's surface points are placed (the object's "sampling").
enum class Sampling {
  kAuto,                // darts, then Delaunay refinement where their surface is not faithful
  kBlueNoise,           // darts (sample_scene)
  kDelaunayRefinement,  // CGAL's Mesh_3 (delaunay_refinement.hpp)
};

struct SceneObject {
  std::unique_ptr<Solid> solid;
  Label material = 1;
  std::array<double, 3> color{0.8, 0.8, 0.8};  // RGB in [0, 1]
  double durability = 1;                       // how slowly it weathers (motion/weathering.hpp)
  Sampling sampling = Sampling::kAuto;
  std::vector<std::string> warnings;  // what is wrong with its input that ddmesh accepts
};

// How the frame loop keeps the surface sampled (resample.hpp); the scene's "resample".
struct ResampleSettings {
  bool surface = true;            // split, merge and drop surface points (the lattice is kept in
                                  // any case)
  double split_above = 1.8;       // split surface edges longer than this (units of h)
  bool split_on_curve = true;     // the new point on the smooth surface through the edge's ends
                                  // ("split_at": "curve"), or at its midpoint ("midpoint")
  double merge_below = 0.6;       // drop a surface point this close to another (units of h)
  double floater_distance = 2.0;  // drop object points this far from every surface (units of h)
  double close_gaps_below = 1.2;  // after relabeling, air between object points thinner than
                                  // this (units of h) and closing fills (close_thin_air); 0: never
  int min_piece_faces = 50;       // after relabeling, a piece of cells bounded by fewer faces
                                  // takes the label around it (remove_shards); 0: never
};

struct Scene {
  std::string name = "scene";
  std::string base_dir;        // the scene file's folder: the relative paths in it are from there
  double spacing = 0.05;       // surface sampling distance h (scene units)
  double domain_margin = 0.5;  // air around the objects' bounding box (scene units)
  std::optional<std::array<Vec3, 2>> domain;  // explicit domain box, instead of the margin
  double lattice_spacing = 3;                 // air lattice spacing, in units of h
  bool interior_lattice = false;              // the lattice also fills the objects' insides
  bool graded_air = true;     // "air": "graded" (GradedLattice, scene/air_lattice.hpp): the air
                              // lattice coarser away from the objects; "uniform": everywhere
                              // lattice_spacing h (the thesis')
  int frames = 30;            // frames after the initial one
  int checkpoint_every = 10;  // frames between checkpoints of a run, 0: none
  double frame_rate = 24;     // frames a second: surface files' velocities are per second
  View view;                  // the PNG pictures' camera direction ("view")
  int picture_width = 960, picture_height = 720;  // the PNG pictures' size ("view": "size")
  std::string remesh = "local";  // how frames are remeshed (SimulationSettings::remesh)
  uint64_t seed = 1;
  std::vector<SceneObject> objects;
  ResampleSettings resample;
  nlohmann::json motion;  // validated by make_motion (motion/motion.hpp)
  nlohmann::json source;  // the scene as read

  // The box the air lattice fills: `domain`, or the objects' bounding box grown by the margin.
  std::array<Vec3, 2> domain_box() const;
  // Color of a material: that of its first object.
  std::array<double, 3> material_color(Label material) const;
};

// The spacing h at which the scene's frame 0 has about `cells` cells (an estimate from the
// objects' area and the domain's volume).
double spacing_for_target_cells(const Scene& scene, double cells);

// Parses a scene. `origin` names the file in error messages; relative mesh paths are taken
// from `base_dir` (the scene file's folder). Unknown keys, wrong types and out-of-range
// values are InputErrors that name the key (and the object index).
Scene parse_scene(const nlohmann::json& json, const std::string& origin,
                  const std::string& base_dir = "");

// Reads a scene from a JSON file, or from a built-in scene of that name.
Scene load_scene(const std::string& file_or_name);

// The built-in scenes (examples/scenes/*.json compiled into the library): name, JSON text.
const std::vector<std::pair<std::string, std::string>>& builtin_scenes();

}  // namespace ddmesh
