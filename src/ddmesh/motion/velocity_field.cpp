#include "ddmesh/motion/velocity_field.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ddmesh {

namespace {

constexpr double kPi = std::numbers::pi;

double sin2(double a) {
  const double s = std::sin(a);
  return s * s;
}

}  // namespace

const std::vector<std::string>& field_names() {
  static const std::vector<std::string> names{"enright", "vortex", "rotation"};
  return names;
}

Vec3 field_velocity(const VelocityFieldParams& p, Vec3 x, double t) {
  switch (p.field) {
    case Field::kEnright: {
      // Enright et al. (2002), eq. 29: u = 2 sin^2(pi x) sin(2 pi y) sin(2 pi z),
      // v = -sin(2 pi x) sin^2(pi y) sin(2 pi z), w = -sin(2 pi x) sin(2 pi y) sin^2(pi z),
      // each times cos(pi t / T).
      const double c = std::cos(kPi * t / p.period);
      const double s2x = std::sin(2 * kPi * x.x), s2y = std::sin(2 * kPi * x.y),
                   s2z = std::sin(2 * kPi * x.z);
      return {2 * sin2(kPi * x.x) * s2y * s2z * c, -s2x * sin2(kPi * x.y) * s2z * c,
              -s2x * s2y * sin2(kPi * x.z) * c};
    }
    case Field::kVortex: {
      // LeVeque (1996), the single vortex: u = -sin^2(pi x) sin(2 pi y),
      // v = sin(2 pi x) sin^2(pi y), times cos(pi t / T).
      const double c = std::cos(kPi * t / p.period);
      return {-sin2(kPi * x.x) * std::sin(2 * kPi * x.y) * c,
              std::sin(2 * kPi * x.x) * sin2(kPi * x.y) * c, 0};
    }
    case Field::kRotation: {
      // Zalesak (1979): a solid-body rotation, one turn in T, about (0.5, 0.5) in xy.
      const double w = 2 * kPi / p.period;
      return {w * (0.5 - x.y), w * (x.x - 0.5), 0};
    }
  }
  return {};
}

Vec3 integrate_path(const VelocityFieldParams& p, Vec3 x, double t0, double t1, int steps) {
  const double h = (t1 - t0) / steps;
  for (int s = 0; s < steps; ++s) {
    const double t = t0 + s * h;  // classical RK4
    const Vec3 k1 = field_velocity(p, x, t);
    const Vec3 k2 = field_velocity(p, x + 0.5 * h * k1, t + 0.5 * h);
    const Vec3 k3 = field_velocity(p, x + 0.5 * h * k2, t + 0.5 * h);
    const Vec3 k4 = field_velocity(p, x + h * k3, t + h);
    x += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

double field_max_speed(const VelocityFieldParams& p) {
  switch (p.field) {
    case Field::kEnright:  // |u| <= 2, |v|, |w| <= 1
      return std::sqrt(6.0);
    case Field::kVortex:  // |u|, |v| <= 1
      return std::sqrt(2.0);
    case Field::kRotation:  // at a corner of the unit square, sqrt(0.5) from the axis
      return 2 * kPi / p.period * std::sqrt(0.5);
  }
  return 0;
}

MovedPoints VelocityFieldMotion::advance(const MotionInput& input) {
  const PointSet& in = input.frame.points;
  const double t0 = (input.index - 1 + input.from) * p_.dt,
               t1 = (input.index - 1 + input.to) * p_.dt;
  const int steps = std::max(1, int(std::ceil(p_.substeps * (input.to - input.from) - 1e-9)));
  // Each path on its own (the same positions on any thread count), then the points in order.
  std::vector<Vec3> to(in.size());
#pragma omp parallel for num_threads(input.threads) schedule(static)
  for (int64_t v = 0; v < int64_t(in.size()); ++v) {
    const Vec3 x = in.positions[v];
    to[v] = in.flags[v] & kLatticePoint ? x : integrate_path(p_, x, t0, t1, steps);
  }
  MovedPoints out;
  out.points.for_each_array([&](auto& a) { a.reserve(in.size()); });
  out.previous.reserve(in.size());
  for (size_t v = 0; v < in.size(); ++v) keep_point(out, in, v, to[v]);
  return out;
}

VelocityFieldParams velocity_field_params(const Scene& scene, const JsonReader& r) {
  r.only_keys({"type", "field", "period", "dt", "substeps"});
  VelocityFieldParams p;
  const std::string field = r.string("field", "");
  const auto& names = field_names();
  const auto it = std::find(names.begin(), names.end(), field);
  if (it == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    r.fail("field", r.has("field") ? "unknown field '" + field + "' (known: " + known + ")"
                                   : "missing (one of: " + known + ")");
  }
  p.field = Field(it - names.begin());
  p.period = r.positive("period", 3.0);
  p.dt = r.positive("dt", p.period / std::max(scene.frames, 1));
  p.substeps = int(r.integer("substeps", 2, 1, 1000));
  return p;
}

std::unique_ptr<Motion> make_velocity_field_motion(const Scene& scene, const JsonReader& r) {
  return std::make_unique<VelocityFieldMotion>(velocity_field_params(scene, r));
}

}  // namespace ddmesh
