#include "ddmesh/locate/locator.hpp"

#include <unistd.h>

#include <cmath>
#include <sstream>

#include "ddmesh/core/error.hpp"
#include "ddmesh/locate/brute_force.hpp"
#include "ddmesh/locate/cgal_hierarchy.hpp"
#include "ddmesh/locate/compact_grid.hpp"
#include "ddmesh/locate/fast_grid.hpp"
#include "ddmesh/locate/query_chunks.hpp"
#include "ddmesh/locate/region_grid.hpp"
#include "ddmesh/locate/walk.hpp"

namespace ddmesh {

std::vector<int32_t> PointLocator::locate_all(const std::vector<Vec3>& queries,
                                              const std::vector<int32_t>& near, int threads,
                                              LocateCounters& counters) const {
  const int64_t n = int64_t(queries.size());
  std::vector<int32_t> cells(n);
  auto locate_chunk = [&](int64_t begin, int64_t end, LocateCounters& local) {
    for (int64_t q = begin; q < end; ++q)
      cells[q] = locate(queries[q], near.empty() ? -1 : near[q], local);
  };
  for_each_query_chunk(n, threads, counters, locate_chunk);
  return cells;
}

std::vector<Label> PointLocator::label_all(const std::vector<Vec3>& queries,
                                           const std::vector<int32_t>& near,
                                           const std::vector<Label>& old_labels, int threads,
                                           LocateCounters& counters) const {
  const std::vector<int32_t> cells = locate_all(queries, near, threads, counters);
  const int64_t n = int64_t(queries.size());
  std::vector<Label> labels(n);
  uint64_t outside = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : outside)
  for (int64_t q = 0; q < n; ++q) {
    outside += cells[q] < 0;
    labels[q] = cells[q] < 0 ? kAir : old_labels[cells[q]];
  }
  counters.outside += outside;
  return labels;
}

void check_locator_memory(double bytes, const std::string& what) {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  const double budget = pages > 0 && page > 0 ? double(pages) * double(page) / 2 : 1e10;
  if (bytes <= budget) return;
  std::ostringstream msg;
  msg << what << " would take " << std::llround(bytes / (1 << 20))
      << " MiB, more than half of this machine's memory";
  throw InputError(msg.str());
}

std::vector<std::string> locator_names() {
  return {"cgal", "grid", "grid+", "walk", "walk-lagrange", "region", "brute"};
}

std::unique_ptr<PointLocator> make_locator(const std::string& name, double grid_density) {
  if (!(grid_density >= 0) || !std::isfinite(grid_density)) {  // NaN fails the first test
    std::ostringstream msg;
    msg << "the grid density must be 0 (the locator's default) or a positive number, got "
        << grid_density;
    throw InputError(msg.str());
  }
  if (name == "cgal") return std::make_unique<CgalHierarchyLocator>();
  if (name == "grid") return std::make_unique<CompactGrid>(grid_density > 0 ? grid_density : 1);
  if (name == "grid+") return std::make_unique<FastGrid>(grid_density > 0 ? grid_density : 1.5);
  const double walk_density = grid_density > 0 ? grid_density : 0.125;
  if (name == "walk") return std::make_unique<WalkLocator>(WalkLocator::Start::kJump, walk_density);
  if (name == "walk-lagrange")
    return std::make_unique<WalkLocator>(WalkLocator::Start::kLagrangian, walk_density);
  if (name == "region") return std::make_unique<RegionGrid>(grid_density > 0 ? grid_density : 2);
  if (name == "brute") return std::make_unique<BruteForceLocator>();
  std::string known;
  for (const auto& n : locator_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown locator '" + name + "' (known: " + known + ")");
}

}  // namespace ddmesh
