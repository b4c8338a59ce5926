// ddmesh: the version of this build, for `ddmesh --version`, run.json and ddmesh.__version__.
#pragma once

namespace ddmesh {

// "0.1.0", and " (commit abc1234)" (with "-dirty" for uncommitted changes) when built from a
// git checkout. The number comes from CMakeLists.txt's project(VERSION), its one place.
const char* version();

}  // namespace ddmesh
