// ddmesh: how true a surface is to a shape, the figures of Enright et al. (2002)'s tests and
// of their followers: volume, distance from the exact shape, pieces, and roughness.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "ddmesh/core/vec3.hpp"
#include "ddmesh/shapes/solid.hpp"

namespace ddmesh {

struct SurfaceFidelity {
  double volume = 0;                // enclosed by the surface (divergence theorem, |sum|)
  double rms_distance = 0;          // of the faces' vertices and centroids from the exact shape
  double max_distance = 0;          //   (|signed distance|, scene units)
  int64_t pieces = 0;               // connected pieces (faces joined across edges)
  int64_t largest_piece_faces = 0;  //   and the faces of the largest
  double crease_p99_deg = 0;        // MaterialStats::crease_p99_deg
  int64_t faces = 0;
  double smooth_crease_p99_deg = 0;  // MaterialStats' too, with the exact shape's sharp edges
  double edge_share = 0;             //   given

  // The share of the faces in pieces other than the largest.
  double stray_share() const;
};

// The figures of a triangle surface V (#V by 3), F (#F by 3, consistently oriented), against
// `exact` (the shape it should be); pieces and creases as material_stats counts them.
SurfaceFidelity surface_fidelity(const std::vector<Vec3>& V,
                                 const std::vector<std::array<uint32_t, 3>>& F, const Solid& exact);

// The same against a shape given by its signed distance, with at_edge(p) telling the points
// at its sharp edges (for smooth_crease_p99_deg and edge_share).
SurfaceFidelity surface_fidelity(const std::vector<Vec3>& V,
                                 const std::vector<std::array<uint32_t, 3>>& F,
                                 const std::function<double(Vec3)>& signed_distance,
                                 const std::function<bool(Vec3)>& at_edge);

}  // namespace ddmesh
