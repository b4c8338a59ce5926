#include "ddmesh/motion/weathering.hpp"

#include <algorithm>
#include <cmath>

#include "ddmesh/core/chunked.hpp"
#include "ddmesh/core/random.hpp"
#include "ddmesh/surface/curvature.hpp"

namespace ddmesh {

double DurabilityField::at(Vec3 p) const {
  if (!noise) return 1.0;
  // Value noise: seeded values at the integer lattice of p / scale, blended with the
  // smoothstep of the fractional part (trilinear), giving a field in [0, 1].
  const Vec3 q = (1.0 / noise_scale) * p;
  const double fx = std::floor(q.x), fy = std::floor(q.y), fz = std::floor(q.z);
  auto smooth = [](double t) { return t * t * (3 - 2 * t); };
  const double t[3] = {smooth(q.x - fx), smooth(q.y - fy), smooth(q.z - fz)};
  double value = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int a = corner & 1, b = (corner >> 1) & 1, c = (corner >> 2) & 1;
    const double w = (a ? t[0] : 1 - t[0]) * (b ? t[1] : 1 - t[1]) * (c ? t[2] : 1 - t[2]);
    const uint64_t key = mix64(seed) ^ (uint64_t(int64_t(fx) + a) * 73856093u) ^
                         (uint64_t(int64_t(fy) + b) * 19349663u);
    value += w * hash_uniform(key, uint64_t(int64_t(fz) + c), 7);
  }
  return noise_min + (noise_max - noise_min) * value;
}

namespace {

// `passes` times, each vertex's value becomes the mean of the values at the corners of its
// faces, weighted by the corners' areas (its own value counts once per face, a neighbor's
// once per face they share): a low-pass filter over about `passes` rings.
void smooth_over_rings(const MaterialSurface& s, const std::vector<double>& area,
                       std::vector<double>& value, int passes, int threads) {
  std::vector<double> sum(value.size()), weight(value.size());
  for (int pass = 0; pass < passes; ++pass) {
    // Each thread sums over the faces for the vertices of its part only, in face order.
    for_each_part(value.size(), threads, [&](size_t lo, size_t hi) {
      std::fill(sum.begin() + ptrdiff_t(lo), sum.begin() + ptrdiff_t(hi), 0.0);
      std::fill(weight.begin() + ptrdiff_t(lo), weight.begin() + ptrdiff_t(hi), 0.0);
      for (const auto& f : s.faces)
        for (uint32_t a : f) {
          if (a < lo || a >= hi) continue;
          for (uint32_t b : f) {
            sum[a] += area[b] * value[b];
            weight[a] += area[b];
          }
        }
    });
    for_each_index(value.size(), threads, [&](size_t v) {
      if (weight[v] > 0) value[v] = sum[v] / weight[v];
    });
  }
}

}  // namespace

void WeatheringMotion::initialize(PointSet& points) {
  for (size_t v = 0; v < points.size(); ++v) {
    const int32_t o = points.object[v];
    const double object =
        o >= 0 && size_t(o) < p_.object_durability.size() ? p_.object_durability[o] : 1.0;
    points.durability[v] = float(object * p_.durability.at(points.positions[v]));
  }
}

MovedPoints WeatheringMotion::advance(const MotionInput& input) {
  const PointSet& in = input.frame.points;
  const auto& P = in.positions;
  // Drive and inward direction of every (surface, vertex) that touches air.
  struct Move {
    uint32_t vertex;
    Vec3 normal;
    double drive;
  };
  std::vector<Move> moves;
  double largest = 0;
  for (const MaterialSurface& s : input.surfaces) {
    std::vector<uint8_t> touches_air(s.vertices.size(), 0);
    for (size_t f = 0; f < s.faces.size(); ++f)
      if (s.across[f] == kAir)
        for (uint32_t v : s.faces[f]) touches_air[v] = 1;
    VertexCurvature k = vertex_curvature(P, s, input.threads);
    smooth_over_rings(s, k.area, k.mean, p_.smoothing, input.threads);
    double mean = 0, area = 0;  // area-weighted mean H over the vertices that move
    for (size_t v = 0; v < s.vertices.size(); ++v)
      if (touches_air[v]) {
        mean += k.area[v] * k.mean[v];
        area += k.area[v];
      }
    mean = area > 0 ? mean / area : 0;
    for (size_t v = 0; v < s.vertices.size(); ++v) {
      const uint32_t frame_vertex = s.vertices[v];
      if (!touches_air[v] || (in.flags[frame_vertex] & kLatticePoint)) continue;
      const double h =
          p_.mode == WeatheringMode::kErode ? std::max(k.mean[v], 0.0) : k.mean[v] - mean;
      const double drive = h / std::max(double(in.durability[frame_vertex]), 1e-6);
      moves.push_back({frame_vertex, k.normal[v], drive});
      largest = std::max(largest, std::abs(drive));
    }
  }
  std::vector<Vec3> offset(in.size(), Vec3{});
  std::vector<uint8_t> count(in.size(), 0);
  const double scale = largest > 0 ? p_.rate * p_.spacing / largest : 0;
  for (const Move& m : moves) {
    offset[m.vertex] -= scale * m.drive * m.normal;
    count[m.vertex] = uint8_t(std::min(count[m.vertex] + 1, 255));
  }
  MovedPoints out;
  for (size_t v = 0; v < in.size(); ++v)
    keep_point(out, in, v, count[v] ? P[v] + (1.0 / count[v]) * offset[v] : P[v]);
  return out;
}

std::unique_ptr<Motion> make_weathering_motion(const Scene& scene, const JsonReader& r) {
  r.only_keys({"type", "mode", "rate", "smoothing", "durability"});
  WeatheringParams p;
  const std::string mode = r.string("mode", "normalize");
  if (mode == "erode")
    p.mode = WeatheringMode::kErode;
  else if (mode != "normalize")
    r.fail("mode", "unknown mode '" + mode + "' (known: erode, normalize)");
  p.rate = r.positive("rate", p.rate);
  if (p.rate > 0.5) r.fail("rate", "must be in (0, 0.5] (units of spacing a frame)");
  p.smoothing = int(r.integer("smoothing", p.smoothing, 0, 20));
  p.spacing = scene.spacing;
  if (r.has("durability")) {
    const JsonReader d = r.child("durability");
    const std::string type = d.string("type", "");
    if (type == "noise") {
      d.only_keys({"type", "scale", "min", "max"});
      p.durability.noise = true;
      p.durability.noise_scale = d.positive("scale", p.durability.noise_scale);
      p.durability.noise_min = d.positive("min", p.durability.noise_min);
      p.durability.noise_max = d.positive("max", p.durability.noise_max);
      if (!(p.durability.noise_min <= p.durability.noise_max))
        d.fail("max", "must not be less than min");
    } else if (type == "uniform") {
      d.only_keys({"type"});
    } else {
      d.fail("type", d.has("type") ? "unknown durability '" + type + "' (known: uniform, noise)"
                                   : "missing (one of: uniform, noise)");
    }
  }
  p.durability.seed = scene.seed;
  for (const auto& o : scene.objects) p.object_durability.push_back(o.durability);
  return std::make_unique<WeatheringMotion>(std::move(p));
}

}  // namespace ddmesh
