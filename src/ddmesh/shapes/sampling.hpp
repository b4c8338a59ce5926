// ddmesh: the initial mesh: surface samples, an air lattice, labels from the solids.
#pragma once

#include <vector>

#include "ddmesh/mesh.hpp"
#include "ddmesh/scene.hpp"

namespace ddmesh {

// Blue-noise samples of every object's surface, at least h = scene.spacing apart (Poisson-
// disk dart throwing, Cook 1986), after points along sharp edges and at corners (at most h
// apart along the edges); samples of
// curved surfaces are moved along the normal by a seeded 1e-3 h, which breaks the
// cosphericity that slows Delaunay down. Then a lattice of air points, spacing
// scene.lattice_spacing * h, over scene.domain_box(), with the points closer than half a lattice
// spacing to an object, or inside one, left out. Ids are 0..#V-1; object is the index of the
// sampled object, -1 for lattice points.
PointSet sample_scene(const Scene& scene);

// How close to an object's surface an air lattice point may be: half a lattice spacing.
inline double lattice_clearance(const Scene& scene) {
  return 0.5 * scene.lattice_spacing * scene.spacing;
}

// Label of each cell: the material of the first object containing its circumcenter, air
// where none does (thesis chapter 3.1).
std::vector<Label> label_from_solids(const std::vector<Vec3>& positions, const TetMesh& mesh,
                                     const std::vector<SceneObject>& objects, int threads);

}  // namespace ddmesh
