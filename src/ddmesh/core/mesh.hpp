// ddmesh: the labeled Delaunay tetrahedral mesh of one frame, as flat arrays.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "ddmesh/core/vec3.hpp"

namespace ddmesh {

// Material label of a cell. 0 is air; every other value is an object's material.
using Label = int32_t;
constexpr Label kAir = 0;

// Per-vertex flags carried with a point from frame to frame (Lagrangian attributes).
enum VertexFlag : uint8_t {
  kLatticePoint = 1,     // a point of the air lattice, not of an object's surface
  kShared = 2,           // came to lie inside another object's material (collision); for good
  kInteriorLattice = 4,  // a point of the optional interior lattice, moving with its object
  kRefined = 8,          // placed by Delaunay refinement: never merged away (it may be closer than
                         // h to others because the surface needs it there)
};

// The points of a frame. All arrays have #V entries.
struct PointSet {
  std::vector<Vec3> positions;    // #V positions
  std::vector<uint64_t> ids;      // #V stable ids, unique within a frame, kept across frames
  std::vector<int32_t> object;    // #V index of the scene object that made the point, -1 if none
  std::vector<uint8_t> flags;     // #V VertexFlag bits
  std::vector<float> durability;  // #V how slowly the point weathers (1: the default)

  size_t size() const { return positions.size(); }
  void push_back(Vec3 p, uint64_t id, int32_t obj, uint8_t fl, float dur = 1.0f) {
    positions.push_back(p);
    ids.push_back(id);
    object.push_back(obj);
    flags.push_back(fl);
    durability.push_back(dur);
  }
  // Point v of `from`, every attribute, at `position`.
  void push_back_from(const PointSet& from, size_t v, Vec3 position) {
    push_back(position, from.ids[v], from.object[v], from.flags[v], from.durability[v]);
  }

  // Calls f on each per-point array, in the order above (the checkpoint's order).
  template <typename F>
  void for_each_array(F&& f) {
    f(positions), f(ids), f(object), f(flags), f(durability);
  }
  template <typename F>
  void for_each_array(F&& f) const {
    f(positions), f(ids), f(object), f(flags), f(durability);
  }

  // Whether every array has size() entries.
  bool consistent() const {
    bool same = true;
    for_each_array([&](const auto& a) { same = same && a.size() == size(); });
    return same;
  }

  // The points at `indices` (any order, a permutation say), every attribute.
  PointSet select(const std::vector<uint32_t>& indices) const {
    PointSet out;
    out.for_each_array([&](auto& a) { a.reserve(indices.size()); });
    for (uint32_t v : indices) out.push_back_from(*this, v, positions[v]);
    return out;
  }

  // Keeps only the points at `kept` (increasing indices), in place.
  void keep_only(const std::vector<uint32_t>& kept) { for_each_array(KeepOnly{kept}); }

  // The same for any per-point array: keeps values[kept[i]] as values[i].
  struct KeepOnly {
    const std::vector<uint32_t>& kept;
    template <typename T>
    void operator()(std::vector<T>& values) const {
      for (size_t i = 0; i < kept.size(); ++i) values[i] = values[kept[i]];
      values.resize(kept.size());
    }
  };
};

// The CGAL triangulation (with its Delaunay hierarchy) a mesh was extracted from, kept only
// for the `cgal` locator; opaque outside delaunay.cpp and locate/cgal_hierarchy.cpp.
struct CgalTriangulation;

// A tetrahedral mesh over a PointSet's positions.
//   cells      #C by 4 vertex indices, each positively oriented (orientation(v0,v1,v2,v3) > 0)
//   neighbors  #C by 4: neighbors[c][i] is the cell across the face opposite vertex i, -1 on the
//   hull labels     #C material labels (may be empty while the mesh is unlabeled)
struct TetMesh {
  std::vector<std::array<uint32_t, 4>> cells;
  std::vector<std::array<int32_t, 4>> neighbors;
  std::vector<Label> labels;
  std::shared_ptr<const CgalTriangulation> triangulation;  // the CGAL triangulation, or null

  size_t size() const { return cells.size(); }
  // The face of cell c that cell d lies across (4 when d is not a neighbor of c).
  int face_towards(int32_t c, int32_t d) const {
    const auto& n = neighbors[c];
    return int(std::find(n.begin(), n.end(), d) - n.begin());
  }
};

// One frame: points, their Delaunay mesh, the cell labels.
struct Frame {
  PointSet points;
  TetMesh mesh;
};

}  // namespace ddmesh
