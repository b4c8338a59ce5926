#include "ddmesh/shapes/solid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ddmesh {

namespace {

constexpr double kPi = std::numbers::pi;

Vec3 rotate_xyz(Vec3 v, Vec3 deg) {
  const double rx = deg.x * kPi / 180, ry = deg.y * kPi / 180, rz = deg.z * kPi / 180;
  v = {v.x, std::cos(rx) * v.y - std::sin(rx) * v.z, std::sin(rx) * v.y + std::cos(rx) * v.z};
  v = {std::cos(ry) * v.x + std::sin(ry) * v.z, v.y, -std::sin(ry) * v.x + std::cos(ry) * v.z};
  return {std::cos(rz) * v.x - std::sin(rz) * v.y, std::sin(rz) * v.x + std::cos(rz) * v.y, v.z};
}

Vec3 unrotate_xyz(Vec3 v, Vec3 deg) {
  const double rx = deg.x * kPi / 180, ry = deg.y * kPi / 180, rz = deg.z * kPi / 180;
  v = {std::cos(rz) * v.x + std::sin(rz) * v.y, -std::sin(rz) * v.x + std::cos(rz) * v.y, v.z};
  v = {std::cos(ry) * v.x - std::sin(ry) * v.z, v.y, std::sin(ry) * v.x + std::cos(ry) * v.z};
  return {v.x, std::cos(rx) * v.y + std::sin(rx) * v.z, -std::sin(rx) * v.y + std::cos(rx) * v.z};
}

Vec3 normalized(Vec3 v) { return v / norm(v); }

class Sphere final : public Solid {
 public:
  Sphere(double r, Transform t) : Solid(t), r_(r) {}
  std::string shape() const override { return "sphere"; }

 protected:
  double local_signed_distance(Vec3 p) const override { return norm(p) - r_; }
  double local_area() const override { return 4 * kPi * r_ * r_; }
  double local_volume() const override { return 4.0 / 3.0 * kPi * r_ * r_ * r_; }
  Vec3 local_half_extent() const override { return {r_, r_, r_}; }
  SurfacePoint local_sample(Rng& rng) const override {
    // Archimedes: z uniform in [-1, 1] and a uniform angle give a uniform point on the sphere.
    const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * kPi);
    const double s = std::sqrt(std::max(0.0, 1 - z * z));
    const Vec3 n{s * std::cos(phi), s * std::sin(phi), z};
    return {r_ * n, n};
  }

 private:
  double r_;
};

class Box final : public Solid {
 public:
  Box(Vec3 size, Transform t) : Solid(t), e_(0.5 * size) {}
  std::string shape() const override { return "box"; }
  bool smooth() const override { return false; }

  std::vector<Vec3> feature_points(double spacing) const override {
    // The 8 corners and points spaced evenly along the 12 edges.
    std::vector<Vec3> pts;
    for (int axis = 0; axis < 3; ++axis) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const double len = 2 * e_[axis] * transform_.scale;
      const int n = std::max(1, int(std::ceil(len / spacing - 1e-9)));
      for (int sa = -1; sa <= 1; sa += 2)
        for (int sb = -1; sb <= 1; sb += 2)
          for (int k = (axis == 0 ? 0 : 1); k <= (axis == 0 ? n : n - 1); ++k) {
            Vec3 p;
            p[axis] = -e_[axis] + 2 * e_[axis] * k / n;
            p[a] = sa * e_[a];
            p[b] = sb * e_[b];
            pts.push_back(transform_.apply(p));
          }
    }
    return pts;
  }

 protected:
  double local_signed_distance(Vec3 p) const override {
    const Vec3 q{std::fabs(p.x) - e_.x, std::fabs(p.y) - e_.y, std::fabs(p.z) - e_.z};
    const Vec3 outside = max(q, Vec3{});
    return norm(outside) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
  }
  double local_area() const override { return 8 * (e_.x * e_.y + e_.y * e_.z + e_.z * e_.x); }
  double local_volume() const override { return 8 * e_.x * e_.y * e_.z; }
  Vec3 local_half_extent() const override { return e_; }
  SurfacePoint local_sample(Rng& rng) const override {
    const double areas[3] = {e_.y * e_.z, e_.z * e_.x, e_.x * e_.y};  // faces normal to x, y, z
    double pick = rng.uniform(0, areas[0] + areas[1] + areas[2]);
    int axis = 0;
    while (axis < 2 && pick >= areas[axis]) pick -= areas[axis++];
    const double side = rng.uniform() < 0.5 ? -1.0 : 1.0;
    Vec3 p, n;
    for (int i = 0; i < 3; ++i) p[i] = rng.uniform(-e_[i], e_[i]);
    p[axis] = side * e_[axis];
    n[axis] = side;
    return {p, n};
  }

 private:
  Vec3 e_;
};

class Torus final : public Solid {
 public:
  Torus(double R, double r, Transform t) : Solid(t), R_(R), r_(r) {}
  std::string shape() const override { return "torus"; }

 protected:
  double local_signed_distance(Vec3 p) const override {
    const double q = std::hypot(p.x, p.y) - R_;
    return std::hypot(q, p.z) - r_;
  }
  double local_area() const override { return 4 * kPi * kPi * R_ * r_; }
  double local_volume() const override { return 2 * kPi * kPi * R_ * r_ * r_; }
  Vec3 local_half_extent() const override { return {R_ + r_, R_ + r_, r_}; }
  SurfacePoint local_sample(Rng& rng) const override {
    // The area element is r (R + r cos v) du dv: draw v by rejection against R + r.
    const double u = rng.uniform(0, 2 * kPi);
    double v;
    do v = rng.uniform(0, 2 * kPi);
    while (rng.uniform() * (R_ + r_) > R_ + r_ * std::cos(v));
    const Vec3 n{std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
    return {Vec3{R_ * std::cos(u), R_ * std::sin(u), 0} + r_ * n, n};
  }

 private:
  double R_, r_;
};

}  // namespace

Vec3 Transform::rotate(Vec3 v) const { return rotate_xyz(v, rotate_deg); }
Vec3 Transform::apply(Vec3 local) const { return translate + scale * rotate(local); }
Vec3 Transform::apply_inverse(Vec3 world) const {
  return unrotate_xyz(world - translate, rotate_deg) / scale;
}

std::array<Vec3, 2> Solid::bounding_box() const {
  const Vec3 e = local_half_extent();
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi = -lo;
  for (int k = 0; k < 8; ++k) {
    const Vec3 c = transform_.apply({k & 1 ? e.x : -e.x, k & 2 ? e.y : -e.y, k & 4 ? e.z : -e.z});
    lo = min(lo, c);
    hi = max(hi, c);
  }
  return {lo, hi};
}

SurfacePoint Solid::sample_surface(Rng& rng) const {
  const SurfacePoint s = local_sample(rng);
  return {transform_.apply(s.position), normalized(transform_.rotate(s.normal))};
}

std::unique_ptr<Solid> make_sphere(double radius, Transform t) {
  return std::make_unique<Sphere>(radius, t);
}
std::unique_ptr<Solid> make_box(Vec3 size, Transform t) { return std::make_unique<Box>(size, t); }
std::unique_ptr<Solid> make_torus(double major_radius, double minor_radius, Transform t) {
  return std::make_unique<Torus>(major_radius, minor_radius, t);
}

}  // namespace ddmesh
