// ddmesh: the error a user can fix (bad scene, bad file, bad option).
// The command line maps InputError to exit code 2 and any other exception to 1.
#pragma once

#include <stdexcept>
#include <string>

namespace ddmesh {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ddmesh
