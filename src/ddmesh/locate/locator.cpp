#include "ddmesh/locate/locator.hpp"

#include "ddmesh/error.hpp"
#include "ddmesh/locate/brute_force.hpp"
#include "ddmesh/locate/compact_grid.hpp"

namespace ddmesh {

std::vector<std::string> locator_names() { return {"grid", "brute"}; }

std::unique_ptr<PointLocator> make_locator(const std::string& name, double grid_density) {
  if (name == "grid") return std::make_unique<CompactGrid>(grid_density);
  if (name == "brute") return std::make_unique<BruteForceLocator>();
  std::string known;
  for (const auto& n : locator_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown locator '" + name + "' (known: " + known + ")");
}

}  // namespace ddmesh
