// ddmesh: VTK XML files for ParaView: the tetrahedral mesh of a frame (.vtu) and the
// collection of a run's frames (.pvd).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

// The frame as a VTK XML UnstructuredGrid, raw appended binary (UInt64 headers): points,
// tetrahedra (every finite cell, air included), cell data `material`, point data `id`,
// `object` (-1 for lattice points), `previous_position` and `velocity` (the displacement
// since then times frame_rate, frames a second).
//   previous  #V where each point was in the previous frame
std::string encode_vtu(const Frame& frame, const std::vector<Vec3>& previous, double frame_rate);

// A ParaView collection: one DataSet per (timestep, file name relative to the .pvd).
std::string encode_pvd(const std::vector<std::pair<int, std::string>>& datasets);

}  // namespace ddmesh
