// ddmesh built without OpenVDB: VDB files are refused, saying how to get it (vdb.hpp).
#include "ddmesh/core/error.hpp"
#include "ddmesh/io/vdb.hpp"

namespace ddmesh {

namespace {

[[noreturn]] void refuse(const std::string& what) {
  throw InputError(what +
                   " needs OpenVDB, and this ddmesh was built without it: "
                   "apt-get install libopenvdb-dev (scripts/setup.sh --bench), then "
                   "build again");
}

}  // namespace

bool have_openvdb() { return false; }

std::unique_ptr<VelocityGrid> VelocityGrid::read(const std::string& path, const std::string&) {
  refuse(path + ": a VDB velocity grid");
}

std::string encode_vdb_level_sets(const std::vector<LevelSetMesh>&, double, double) {
  refuse("--format vdb");
}

}  // namespace ddmesh
