#include "ddmesh/sampling/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "ddmesh/core/geometry.hpp"
#include "ddmesh/core/random.hpp"
#include "ddmesh/sampling/delaunay_refinement.hpp"
#include "ddmesh/sampling/disk_grid.hpp"
#include "ddmesh/scene/air_lattice.hpp"

namespace ddmesh {

namespace {

// Dart throwing stops after this many tries per expected sample (area / h^2).
constexpr double kTriesPerSample = 40;

// Whether an air lattice point at p is clear of every object: farther than half a lattice
// spacing from its surface, outside.
bool clear_of_objects(const Scene& scene, Vec3 p) {
  for (const auto& o : scene.objects)
    if (o.solid->signed_distance(p) <= lattice_clearance(scene)) return false;
  return true;
}

// The uniform lattice over the domain, regular but for a seeded 1e-3 jitter (cospherical
// lattice points are a degenerate input for Delaunay): its air points unless the air is
// graded, and (if the scene asks) its interior points, deep inside an object, which move
// with it.
void uniform_lattice(const Scene& scene, Rng& rng, PointSet& points) {
  if (scene.graded_air && !scene.interior_lattice) return;
  const auto [lo, hi] = scene.domain_box();
  const double s = scene.lattice_spacing * scene.spacing;
  std::array<int64_t, 3> n;
  for (int i = 0; i < 3; ++i) n[i] = std::max<int64_t>(1, int64_t(std::ceil((hi[i] - lo[i]) / s)));
  for (int64_t k = 0; k <= n[2]; ++k)
    for (int64_t j = 0; j <= n[1]; ++j)
      for (int64_t i = 0; i <= n[0]; ++i) {
        Vec3 p{lo.x + (hi.x - lo.x) * i / n[0], lo.y + (hi.y - lo.y) * j / n[1],
               lo.z + (hi.z - lo.z) * k / n[2]};
        bool air = true;
        int32_t inside = -1;
        for (size_t o = 0; o < scene.objects.size(); ++o) {
          const double d = scene.objects[o].solid->signed_distance(p);
          air = air && d > lattice_clearance(scene);
          if (d < -lattice_clearance(scene) && inside < 0) inside = int32_t(o);
        }
        if (air && scene.graded_air) continue;  // GradedLattice places the air
        if (!air && !(scene.interior_lattice && inside >= 0)) continue;
        const bool boundary = i == 0 || j == 0 || k == 0 || i == n[0] || j == n[1] || k == n[2];
        if (!boundary)  // keep the domain's faces flat so that its hull stays a box
          p += 1e-3 * s * Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        if (air)
          points.push_back(p, points.size(), -1, kLatticePoint);
        else
          points.push_back(p, points.size(), inside, kInteriorLattice);  // moves with it
      }
}

}  // namespace

PointSet sample_scene(const Scene& scene, const std::vector<uint8_t>& refined) {
  const double h = scene.spacing;
  PointSet points;
  Rng rng(mix64(scene.seed));
  DiskGrid disks(h);
  auto accept = [&](Vec3 p, int32_t object, uint8_t flags = 0) {
    points.push_back(p, points.size(), object, flags);
    disks.insert(p);
  };

  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Solid& solid = *scene.objects[o].solid;
    if (refined.at(o)) {
      for (const Vec3& p : delaunay_refinement_points(solid, h, mix64(scene.seed + o)))
        accept(p, int32_t(o), kRefined);
      continue;
    }
    // Sharp features first, at most h apart along their edges: each is kept unless a point
    // lies within h/2 (the same feature of another object), then registered so that the
    // darts keep h away from it.
    DiskGrid features(0.5 * h);
    for (const Vec3& p : solid.feature_points(h))
      if (features.free(p)) {
        features.insert(p);
        accept(p, int32_t(o));
      }
    const double offset = solid.smooth() ? 1e-3 * h : 0.0;
    const auto tries = uint64_t(std::ceil(kTriesPerSample * solid.area() / (h * h)));
    for (uint64_t t = 0; t < tries; ++t) {
      const SurfacePoint s = solid.sample_surface(rng);
      if (!disks.free(s.position)) continue;
      accept(s.position + rng.uniform(-offset, offset) * s.normal, int32_t(o));
    }
  }

  const size_t object_points = points.size();
  uniform_lattice(scene, rng, points);
  if (scene.graded_air) {
    const GradedLattice lattice(scene);
    const std::vector<Vec3> near(points.positions.begin(),
                                 points.positions.begin() + ptrdiff_t(object_points));
    for (uint64_t key : lattice.wanted(near)) {
      const Vec3 p = lattice.position(key);
      if (clear_of_objects(scene, p)) points.push_back(p, points.size(), -1, kLatticePoint);
    }
  }
  return spatially_ordered(std::move(points));
}

PointSet spatially_ordered(PointSet points) {
  const size_t n = points.size();
  Vec3 lo = n ? points.positions[0] : Vec3{}, hi = lo;
  for (const Vec3& p : points.positions) lo = min(lo, p), hi = max(hi, p);
  // Morton key: the bits of the three 21-bit grid coordinates interleaved.
  auto key = [&](Vec3 p) {
    uint64_t k = 0;
    for (int a = 0; a < 3; ++a) {
      const double extent = hi[a] - lo[a];
      const double t = extent > 0 ? (p[a] - lo[a]) / extent * double(1 << 21) : 0;
      const uint64_t c = std::min<uint64_t>(uint64_t(std::max(t, 0.0)), (1u << 21) - 1);
      for (int b = 0; b < 21; ++b) k |= ((c >> b) & 1) << (3 * b + a);
    }
    return k;
  };
  std::vector<std::pair<uint64_t, uint32_t>> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = {key(points.positions[i]), uint32_t(i)};
  std::sort(order.begin(), order.end());
  std::vector<uint32_t> sorted(n);
  for (size_t i = 0; i < n; ++i) sorted[i] = order[i].second;
  PointSet out = points.select(sorted);
  for (size_t i = 0; i < n; ++i) out.ids[i] = i;  // ids in the new order
  return out;
}

std::vector<Label> label_from_solids(const std::vector<Vec3>& positions, const TetMesh& mesh,
                                     const std::vector<SceneObject>& objects, int threads) {
  const int64_t n = int64_t(mesh.size());
  std::vector<Label> labels(n, kAir);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t c = 0; c < n; ++c) {
    const auto& v = mesh.cells[c];
    const Vec3 cc =
        circumcenter({positions[v[0]], positions[v[1]], positions[v[2]], positions[v[3]]});
    for (const auto& obj : objects)
      if (obj.solid->contains(cc)) {
        labels[c] = obj.material;
        break;
      }
  }
  return labels;
}

}  // namespace ddmesh
