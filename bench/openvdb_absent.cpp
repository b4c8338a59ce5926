// openvdb_advection.hpp in a build without OpenVDB: nothing to compare with.
#include "openvdb_advection.hpp"

namespace ddmesh {

std::optional<LevelSetRun> openvdb_advection(const Solid&, double, const VelocityFieldParams&, int,
                                             const std::vector<int>&, int) {
  return std::nullopt;
}

}  // namespace ddmesh
