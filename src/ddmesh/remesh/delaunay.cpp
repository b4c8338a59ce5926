#include "ddmesh/remesh/delaunay.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <stdexcept>
#include <string>
#include <unordered_map>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include "ddmesh/core/cgal_triangulation.hpp"
#include "ddmesh/core/error.hpp"
#include "ddmesh/core/hash_table.hpp"
#include "ddmesh/core/memory.hpp"
#include "ddmesh/core/stopwatch.hpp"
#include "ddmesh/remesh/bowyer_watson.hpp"
#include "ddmesh/remesh/canonical.hpp"

namespace ddmesh {

namespace {

// CGAL keeps one vertex for points with equal coordinates, its info the index of the last one
// inserted: gives each such vertex the lowest index among its points instead, so that which
// point is kept does not depend on the insertion order.
template <typename Delaunay>
void keep_lowest_duplicate(Delaunay& dt, const std::vector<Vec3>& positions) {
  std::vector<uint8_t> present(positions.size(), 0);
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    present[v->info()] = 1;
  struct Hash {
    size_t operator()(const Vec3& p) const {
      const auto bits = [](double x) { return std::bit_cast<uint64_t>(x + 0.0); };  // -0 is 0
      return size_t(table_hash(bits(p.x), bits(p.y), bits(p.z)));
    }
  };
  struct Equal {
    bool operator()(const Vec3& a, const Vec3& b) const {
      return a.x == b.x && a.y == b.y && a.z == b.z;
    }
  };
  std::unordered_map<Vec3, uint32_t, Hash, Equal> lowest_merged;
  for (uint32_t i = 0; i < positions.size(); ++i)
    if (!present[i]) lowest_merged.try_emplace(positions[i], i);  // the first is the lowest
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (const auto it = lowest_merged.find(positions[v->info()]); it != lowest_merged.end())
      v->info() = std::min(v->info(), it->second);
}

// Inserts the points (spatially sorted, each with its index as info) and extracts the
// finite cells in canonical order (canonicalize). With keep_infos, the cells' infos are
// renumbered to match.
template <typename Delaunay>
Tetrahedralization triangulate(Delaunay& dt, const std::vector<Vec3>& positions, bool keep_infos) {
  Stopwatch clock;
  const auto input = cgal::indexed_points(positions);
  dt.insert(input.begin(), input.end());
  if (dt.dimension() < 3) {
    if (positions.size() < 4)
      throw InputError("a tetrahedral mesh needs at least 4 points, got " +
                       std::to_string(positions.size()));
    throw InputError("all " + std::to_string(positions.size()) + " points lie in one " +
                     (dt.dimension() == 2 ? "plane" : "line or point") +
                     ": a tetrahedral mesh needs 4 points not in one plane");
  }

  Tetrahedralization out;
  out.parts.triangulate = clock.lap();
  if (dt.number_of_vertices() < positions.size()) keep_lowest_duplicate(dt, positions);
  out.kept.reserve(dt.number_of_vertices());
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    out.kept.push_back(v->info());
  std::sort(out.kept.begin(), out.kept.end());
  std::vector<uint32_t> compact(positions.size(), UINT32_MAX);
  for (size_t i = 0; i < out.kept.size(); ++i) compact[out.kept[i]] = static_cast<uint32_t>(i);
  if (out.kept.size() < positions.size())  // merged duplicates: renumber the vertex infos
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
      v->info() = compact[v->info()];

  int32_t n = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    c->info() = dt.is_infinite(c) ? -1 : n++;

  TetMesh& mesh = out.mesh;
  mesh.cells.resize(n);
  mesh.neighbors.resize(n);
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    const int32_t id = c->info();
    for (int i = 0; i < 4; ++i) {
      mesh.cells[id][i] = c->vertex(i)->info();
      mesh.neighbors[id][i] = c->neighbor(i)->info();
    }
  }
  out.parts.splice = clock.lap();
  const std::vector<int32_t> place = canonicalize(mesh, out.kept.size());
  if (keep_infos)
    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
      c->info() = place[c->info()];
  out.parts.canonical = clock.lap();
  return out;
}

}  // namespace

Tetrahedralization delaunay_tetrahedralize(const std::vector<Vec3>& positions,
                                           bool keep_triangulation) {
  if (!keep_triangulation) {
    cgal::CompactDelaunay dt;
    return triangulate(dt, positions, false);
  }
  auto kept = std::make_shared<CgalTriangulation>();
  Tetrahedralization out = triangulate(kept->dt, positions, true);
  out.mesh.triangulation = std::move(kept);
  return out;
}

Tetrahedralization delaunay_tetrahedralize_parallel(const std::vector<Vec3>& positions, int threads,
                                                    int lock_grid) {
#ifdef CGAL_LINKED_WITH_TBB
  Vec3 lo = positions.empty() ? Vec3{} : positions[0], hi = lo;
  for (const Vec3& p : positions) {
    lo = min(lo, p);
    hi = max(hi, p);
  }
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, size_t(threads));
  cgal::ParallelDelaunay::Lock_data_structure locks(
      CGAL::Bbox_3(lo.x, lo.y, lo.z, hi.x, hi.y, hi.z), lock_grid);
  cgal::ParallelDelaunay dt(&locks);
  return triangulate(dt, positions, false);
#else
  (void)positions, (void)threads, (void)lock_grid;
  throw std::runtime_error("ddmesh was built without TBB: no parallel triangulation");
#endif
}

Tetrahedralization frame_tetrahedralization(const std::vector<Vec3>& positions,
                                            bool keep_triangulation, int threads) {
  if (keep_triangulation) return delaunay_tetrahedralize(positions, true);
#ifdef CGAL_LINKED_WITH_TBB
  // CGAL's parallel insertion is 1.2-1.25x Bowyer-Watson's time on 2 threads (a 3.9 M-cell
  // torus frame: 2.37-2.53 s against 2.93-2.98 s), for about 120 bytes a cell more at its
  // peak (bench memory): taken while that keeps the process under half the machine's memory.
  const double cells = 6.7 * double(positions.size()), extra = 120 * cells;
  if (threads > 1 && double(resident_bytes()) + extra < 0.5 * double(physical_bytes()))
    return delaunay_tetrahedralize_parallel(positions, threads);
#else
  (void)threads;
#endif
  return bowyer_watson_tetrahedralize(positions);
}

struct GrowingDelaunay::Impl {
  cgal::CompactDelaunay dt;
  std::vector<cgal::CompactDelaunay::Cell_handle> slot_cell;  // the cell in each mesh slot
};

namespace {

// Writes a finite cell's vertices and neighbors (their infos: slots, -1 when infinite) into
// its slot of `mesh`.
void copy_cell(cgal::CompactDelaunay::Cell_handle c, TetMesh& mesh) {
  for (int i = 0; i < 4; ++i) {
    mesh.cells[c->info()][i] = c->vertex(i)->info();
    mesh.neighbors[c->info()][i] = c->neighbor(i)->info();
  }
}

}  // namespace

GrowingDelaunay::GrowingDelaunay() : impl_(std::make_unique<Impl>()) {}
GrowingDelaunay::~GrowingDelaunay() = default;

bool GrowingDelaunay::insert(const std::vector<Vec3>& points, size_t first) {
  const auto input = cgal::indexed_points(points, first);
  impl_->dt.insert(input.begin(), input.end());  // spatially sorted, each from the last
  return impl_->dt.number_of_vertices() == points.size();
}

bool GrowingDelaunay::is_3d() const { return impl_->dt.dimension() == 3; }

void GrowingDelaunay::cells(TetMesh& out) {
  const cgal::CompactDelaunay& dt = impl_->dt;
  impl_->slot_cell.clear();
  int32_t n = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    if (dt.is_infinite(c))
      c->info() = -1;
    else
      c->info() = n++, impl_->slot_cell.push_back(c);
  out.cells.resize(n);
  out.neighbors.resize(n);
  out.labels.clear();
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) copy_cell(c, out);
}

bool GrowingDelaunay::update(const std::vector<Vec3>& points, size_t first, TetMesh& mesh,
                             std::vector<int32_t>& placed) {
  using Cell = cgal::CompactDelaunay::Cell_handle;
  cgal::CompactDelaunay& dt = impl_->dt;
  std::vector<Cell>& slot_cell = impl_->slot_cell;
  if (!insert(points, first)) return false;
  // A cell made by the insertions has a new vertex (each has the point whose insertion made
  // it), and its info is whatever its memory held: mark them all -2 (-1 when infinite).
  std::vector<Cell> made;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
    if (v->info() >= first) dt.incident_cells(v, std::back_inserter(made));
  for (Cell c : made) c->info() = dt.is_infinite(c) ? -1 : -2;
  const size_t before = mesh.size();
  std::vector<uint8_t> used(before, 0);
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
    if (c->info() >= 0) used[c->info()] = 1;
  placed.clear();
  auto place = [&](Cell c, size_t slot) {
    if (slot >= used.size()) used.resize(slot + 1, 0), slot_cell.resize(slot + 1);
    c->info() = int32_t(slot), slot_cell[slot] = c, used[slot] = 1;
    placed.push_back(int32_t(slot));
  };
  size_t hole = 0;  // the lowest slot not known to be used
  for (Cell c : made) {
    if (c->info() != -2) continue;  // infinite, or placed already (a cell of two new vertices)
    while (hole < used.size() && used[hole]) ++hole;
    place(c, hole);
  }
  size_t size = used.size();  // move the last cells down into the holes left
  for (;;) {
    while (hole < size && used[hole]) ++hole;
    while (size > hole && !used[size - 1]) --size;
    if (hole >= size) break;
    used[size - 1] = 0;
    place(slot_cell[size - 1], hole);
  }
  slot_cell.resize(size);
  placed.erase(
      std::remove_if(placed.begin(), placed.end(), [&](int32_t s) { return size_t(s) >= size; }),
      placed.end());
  mesh.cells.resize(size);
  mesh.neighbors.resize(size);
  for (int32_t s : placed) {  // and the neighbors' entries towards it
    const Cell c = slot_cell[s];
    copy_cell(c, mesh);
    for (int i = 0; i < 4; ++i)
      if (const Cell n = c->neighbor(i); n->info() >= 0) mesh.neighbors[n->info()][n->index(c)] = s;
  }
  return true;
}

}  // namespace ddmesh
