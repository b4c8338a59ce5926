// ddmesh: label repairs that keep every material surface a 2-manifold after relabeling. Each
// takes `threads` for its passes over the cells and the surfaces; the result is the same on any
// number.
#pragma once

#include <cstddef>
#include <vector>

#include "ddmesh/core/mesh.hpp"

namespace ddmesh {

// Where relabeling leaves the cells of one material meeting around a mesh edge in two or more
// separate fans (a surface edge shared by 4, 6, ... faces: the surface is not a manifold
// there), relabels the cheapest run of cells around that edge, by volume: either a run of
// other cells between two fans becomes the material, or a fan takes the label of the cell
// before it, whichever changes less volume; no cell is relabeled twice. Repeats while edges
// are left, at most `max_rounds` times. Returns the number of cells relabeled.
//   positions  #V positions
//   mesh       labeled cells with neighbors; labels are changed in place
size_t repair_nonmanifold_edges(const std::vector<Vec3>& positions, TetMesh& mesh,
                                int max_rounds = 8, int threads = 1);

// Where a material's surface pinches at a vertex (its faces there form two or more fans: two
// parts touching at a point, or a tunnel closing to one), relabels the piece of the vertex's
// star of least volume, where the star's cells are in pieces joined across the faces at the
// vertex when both are the material or both are not: a piece of the material takes the label
// across from it, any other piece the material. No cell is relabeled twice; vertices of the
// hull are left alone. Repeats while vertices are left, at most `max_rounds` times. Returns
// the number of cells relabeled.
//   positions  #V positions
//   mesh       labeled cells with neighbors; labels are changed in place
size_t repair_pinched_vertices(const std::vector<Vec3>& positions, TetMesh& mesh,
                               int max_rounds = 8, int threads = 1);

// Shards: a piece of cells of one label (cells joined across faces) whose boundary has fewer
// than `min_faces` faces, beside a larger piece of that label, takes the label that most of
// its boundary faces have across them (the hull counts as air; ties to the lowest label).
// These are what relabeling leaves where a surface is thinner than the mesh resolves:
// splinters of an object in the air, bubbles of air in an object, too small to be a feature
// at this spacing (a sphere of 50 faces has a radius of about 1.7 h). A label's largest piece
// is never a shard, however small: an object that shrinks stays. Pieces are searched from the
// surface cells in cell order, each search stopped once its piece is too large to be a shard
// (the cost follows the surfaces, not the cells), and relabeled after all are found: the same
// result on any thread count. Returns the number of cells relabeled.
//   mesh  labeled cells with neighbors; labels are changed in place
size_t remove_shards(TetMesh& mesh, size_t min_faces, int threads = 1);

// Thin air: an air cell whose four corners are object points (none has kLatticePoint in its
// flags), at least two of whose neighbors are one material, and whose thickness (its least
// altitude, 3 V / the area of its largest face) is below max_thickness and less than it was at
// the previous positions, takes that material. Reverse advection keeps an air gap between two
// sides of an object that come together as air long after the mesh can resolve it (in
// Enright's test, crevices 10 h deep in the returned sphere); a gap that closes below the
// resolution now closes, while one that opens (a tear) is left alone. The cells on a surface
// are tested in order, each once: the same result on any thread count. Returns the number
// relabeled.
//   positions  #V positions
//   previous   #V where each point was in the previous frame
//   flags      #V VertexFlag bits
//   mesh       labeled cells with neighbors; labels are changed in place
size_t close_thin_air(const std::vector<Vec3>& positions, const std::vector<Vec3>& previous,
                      const std::vector<uint8_t>& flags, TetMesh& mesh, double max_thickness,
                      int threads = 1);

// Both repairs: edges, then vertices, then edges again where mending a vertex broke one.
size_t repair_surface(const std::vector<Vec3>& positions, TetMesh& mesh, int threads = 1);

}  // namespace ddmesh
