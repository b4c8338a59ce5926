#include "ddmesh/locate/locator.hpp"

#include "ddmesh/error.hpp"
#include "ddmesh/locate/brute_force.hpp"
#include "ddmesh/locate/cgal_hierarchy.hpp"
#include "ddmesh/locate/compact_grid.hpp"
#include "ddmesh/locate/fast_grid.hpp"
#include "ddmesh/locate/walk.hpp"

namespace ddmesh {

std::vector<std::string> locator_names() {
  return {"cgal", "grid", "grid+", "walk", "walk-lagrange", "brute"};
}

std::unique_ptr<PointLocator> make_locator(const std::string& name, double grid_density) {
  if (name == "cgal") return std::make_unique<CgalHierarchyLocator>();
  if (name == "grid") return std::make_unique<CompactGrid>(grid_density > 0 ? grid_density : 1);
  if (name == "grid+") return std::make_unique<FastGrid>(grid_density > 0 ? grid_density : 1);
  const double walk_density = grid_density > 0 ? grid_density : 0.125;
  if (name == "walk") return std::make_unique<WalkLocator>(WalkLocator::Start::kJump, walk_density);
  if (name == "walk-lagrange")
    return std::make_unique<WalkLocator>(WalkLocator::Start::kLagrangian, walk_density);
  if (name == "brute") return std::make_unique<BruteForceLocator>();
  std::string known;
  for (const auto& n : locator_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown locator '" + name + "' (known: " + known + ")");
}

}  // namespace ddmesh
