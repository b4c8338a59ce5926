// ddmesh: the initial mesh: surface samples, an air lattice, labels from the solids.
#pragma once

#include <cstdint>
#include <vector>

#include "ddmesh/core/mesh.hpp"
#include "ddmesh/scene/scene.hpp"

namespace ddmesh {

// Blue-noise samples of every object's surface, at least h = scene.spacing apart (Poisson-
// disk dart throwing, Cook 1986), after points along sharp edges and at corners (at most h
// apart along the edges), or, for the objects whose flag in `refined` (one per object) is set,
// the vertices of a Delaunay refinement (delaunay_refinement.hpp); samples of
// curved surfaces are moved along the normal by a seeded 1e-3 h, which breaks the
// cosphericity that slows Delaunay down. Then the air lattice over scene.domain_box(): the
// graded one that GradedLattice wants around the surface samples (air_lattice.hpp), or, with
// "air": "uniform", a lattice of spacing scene.lattice_spacing * h; either way with the points
// closer than half a lattice spacing to an object, or inside one, left out. The points come
// spatially_ordered; ids are 0..#V-1 in that order; object is the index of the sampled object, -1
// for lattice points.
PointSet sample_scene(const Scene& scene, const std::vector<uint8_t>& refined);

// The points in Morton (Z-curve) order over their bounding box, ids renumbered 0..#V-1: points
// close in space are close in memory, and so are the cells that delaunay_tetrahedralize
// numbers by their lowest vertex. A motion keeps the order (new points go last), so it stays
// spatial over a run, and walks through the mesh touch memory that is near.
PointSet spatially_ordered(PointSet points);

// How close to an object's surface an air lattice point may be: half a lattice spacing.
inline double lattice_clearance(const Scene& scene) {
  return 0.5 * scene.lattice_spacing * scene.spacing;
}

// Label of each cell: the material of the first object containing its circumcenter, air
// where none does (thesis chapter 3.1).
std::vector<Label> label_from_solids(const std::vector<Vec3>& positions, const TetMesh& mesh,
                                     const std::vector<SceneObject>& objects, int threads);

}  // namespace ddmesh
