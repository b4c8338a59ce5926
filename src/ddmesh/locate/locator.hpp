// ddmesh: the common interface of point locators over a frame's tetrahedral mesh.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ddmesh/mesh.hpp"

namespace ddmesh {

// Finds the cell of a tetrahedral mesh that contains a query point. Every locator answers
// with the same cell: the unique cell containing the point, points on faces, edges and
// vertices decided by the symbolic perturbation of tetrahedron_contains (geometry.hpp).
class PointLocator {
 public:
  virtual ~PointLocator() = default;

  // Index the mesh. positions and mesh must outlive the locator (it keeps references).
  virtual void build(const std::vector<Vec3>& positions, const TetMesh& mesh) = 0;

  // Index of the cell containing q, or -1 when q is outside every cell.
  // Adds the number of point-in-tetrahedron tests it made to inside_tests.
  // Safe to call from several threads at once after build().
  virtual int32_t locate(Vec3 q, uint64_t& inside_tests) const = 0;

  // Bytes held by the locator's own index (not counting the mesh).
  virtual size_t memory_bytes() const = 0;
};

// Names accepted by make_locator, for the command line's --locator.
std::vector<std::string> locator_names();

// A new locator by name ("grid", "brute"); throws InputError for an unknown name.
// grid_density is the thesis' rho, used by the grid.
std::unique_ptr<PointLocator> make_locator(const std::string& name, double grid_density = 1.0);

}  // namespace ddmesh
