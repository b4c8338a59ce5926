#include "ddmesh/shapes/solid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ddmesh {

namespace {

constexpr double kPi = std::numbers::pi;

Vec3 normalized(Vec3 v) { return v / norm(v); }

class Sphere final : public Solid {
 public:
  Sphere(double r, Transform t) : Solid(t), r_(r) {}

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
  std::optional<int64_t> euler_characteristic() const override { return 0; }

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

// A capsule: the points within `r` of the segment from a to b.
class Capsule final : public Solid {
 public:
  Capsule(Vec3 a, Vec3 b, double r, Transform t) : Solid(t), a_(a), b_(b), r_(r) {
    const Vec3 axis = b - a;
    length_ = norm(axis);
    w_ = length_ > 0 ? axis / length_ : Vec3{0, 0, 1};
    // An orthonormal frame (u, v, w) around the axis.
    const Vec3 helper = std::fabs(w_.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    u_ = normalized(cross(w_, helper));
    v_ = cross(w_, u_);
  }

 protected:
  double local_signed_distance(Vec3 p) const override {
    const double t = length_ > 0 ? std::clamp(dot(p - a_, w_), 0.0, length_) : 0.0;
    return norm(p - (a_ + t * w_)) - r_;
  }
  double local_area() const override { return 2 * kPi * r_ * length_ + 4 * kPi * r_ * r_; }
  double local_volume() const override {
    return kPi * r_ * r_ * length_ + 4.0 / 3.0 * kPi * r_ * r_ * r_;
  }
  Vec3 local_half_extent() const override {
    const Vec3 e = max(max(a_, -a_), max(b_, -b_));
    return e + Vec3{r_, r_, r_};
  }
  SurfacePoint local_sample(Rng& rng) const override {
    const double side = 2 * kPi * r_ * length_;
    if (rng.uniform(0, local_area()) < side) {  // the cylinder
      const double phi = rng.uniform(0, 2 * kPi), t = rng.uniform(0, length_);
      const Vec3 n = std::cos(phi) * u_ + std::sin(phi) * v_;
      return {a_ + t * w_ + r_ * n, n};
    }
    // The two half spheres together make one sphere (Archimedes, as for the sphere).
    const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * kPi);
    const double s = std::sqrt(std::max(0.0, 1 - z * z));
    const Vec3 n = s * std::cos(phi) * u_ + s * std::sin(phi) * v_ + z * w_;
    return {(z >= 0 ? b_ : a_) + r_ * n, n};
  }

 private:
  Vec3 a_, b_, w_, u_, v_;
  double r_, length_ = 0;
};

// Polynomial smooth minimum (Quilez): min(a, b) rounded over a width k.
double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::fabs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

// The union of solids, their creases rounded by a smooth minimum of width `blend`. Its
// surface is sampled from the parts' surfaces, the points projected onto the blended
// surface by Newton steps; area and volume are estimated numerically, once.
class SmoothUnion final : public Solid {
 public:
  SmoothUnion(std::vector<std::unique_ptr<Solid>> parts, double blend, Transform t)
      : Solid(t), parts_(std::move(parts)), blend_(blend) {
    e_ = {};
    for (const auto& p : parts_) {
      const auto [lo, hi] = p->bounding_box();
      e_ = max(e_, max(max(lo, -lo), max(hi, -hi)));
    }
    e_ += Vec3{blend_, blend_, blend_};
    estimate_area_and_volume();
  }

 protected:
  double local_signed_distance(Vec3 p) const override {
    double d = parts_[0]->signed_distance(p);
    for (size_t i = 1; i < parts_.size(); ++i)
      d = smooth_min(d, parts_[i]->signed_distance(p), blend_);
    return d;
  }
  double local_area() const override { return area_; }
  double local_volume() const override { return volume_; }
  Vec3 local_half_extent() const override { return e_; }
  SurfacePoint local_sample(Rng& rng) const override {
    for (;;) {
      double pick = rng.uniform(0, parts_area_);
      size_t i = 0;
      while (i + 1 < parts_.size() && pick >= parts_[i]->area()) pick -= parts_[i++]->area();
      const SurfacePoint s = parts_[i]->sample_surface(rng);
      // Points of one part deep inside another are not on the union's surface.
      if (local_signed_distance(s.position) < -0.5 * blend_) continue;
      Vec3 p = s.position;
      for (int k = 0; k < 4; ++k) p -= local_signed_distance(p) * gradient(p);
      return {p, normalized(gradient(p))};
    }
  }

 private:
  Vec3 gradient(Vec3 p) const {  // central differences, close to unit length
    const double h = 1e-6 * (1 + norm(e_));
    Vec3 g;
    for (int i = 0; i < 3; ++i) {
      Vec3 d;
      d[i] = h;
      g[i] = (local_signed_distance(p + d) - local_signed_distance(p - d)) / (2 * h);
    }
    return g / std::max(dot(g, g), 1e-300);  // the Newton step direction, grad / |grad|^2
  }
  void estimate_area_and_volume() {
    parts_area_ = 0;
    for (const auto& p : parts_) parts_area_ += p->area();
    // Volume: the midpoint rule on a 160^3 grid over the bounds.
    const int n = 160;
    const Vec3 cell = (2.0 / n) * e_;
    uint64_t inside = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          inside += local_signed_distance(-1.0 * e_ + Vec3{(i + 0.5) * cell.x, (j + 0.5) * cell.y,
                                                           (k + 0.5) * cell.z}) < 0;
    volume_ = double(inside) * cell.x * cell.y * cell.z;
    // Area: the parts' area times the share of their surface points outside the others.
    Rng rng(12345);
    int kept = 0;
    const int tries = 20000;
    for (int t = 0; t < tries; ++t) {
      double pick = rng.uniform(0, parts_area_);
      size_t i = 0;
      while (i + 1 < parts_.size() && pick >= parts_[i]->area()) pick -= parts_[i++]->area();
      const Vec3 p = parts_[i]->sample_surface(rng).position;
      bool outside_others = true;
      for (size_t o = 0; o < parts_.size(); ++o)
        outside_others = outside_others && (o == i || parts_[o]->signed_distance(p) >= 0);
      kept += outside_others;
    }
    area_ = parts_area_ * kept / tries;
  }

  std::vector<std::unique_ptr<Solid>> parts_;
  double blend_;
  Vec3 e_;
  double parts_area_ = 0, area_ = 0, volume_ = 0;
};

// Zalesak's slotted sphere: a sphere of radius r with a slot of width 2a along x, cut from
// its bottom (-y) up to y = b, through all of z. Its surface has three parts: the sphere
// outside the slot, the slot's two walls x = +-a, and its ceiling y = b; the rims where they
// meet are sharp. Areas and volume are exact integrals (Archimedes for the sphere's part),
// the ones over x by the midpoint rule.
class SlottedSphere final : public Solid {
 public:
  SlottedSphere(double r, double width, double depth, Transform t)
      : Solid(t), r_(r), a_(0.5 * width), b_(depth - r) {
    wall_rho_ = std::sqrt(r_ * r_ - a_ * a_);
    ceiling_rho_ = std::sqrt(r_ * r_ - b_ * b_);
    corner_z_ = std::sqrt(r_ * r_ - a_ * a_ - b_ * b_);
    wall_area_ = disk_below(wall_rho_, b_);
    ceiling_area_ = chord_integral(ceiling_rho_, a_) - chord_integral(ceiling_rho_, -a_);
    const int n = 4000;
    double removed_area = 0, removed_volume = 0;
    for (int i = 0; i < n; ++i) {
      const double x = -a_ + (i + 0.5) * 2 * a_ / n, rho = std::sqrt(r_ * r_ - x * x);
      removed_area += 2 * kPi * r_ * (1 - std::acos(std::clamp(b_ / rho, -1.0, 1.0)) / kPi);
      removed_volume += disk_below(rho, b_);
    }
    sphere_area_ = 4 * kPi * r_ * r_ - removed_area * 2 * a_ / n;
    volume_ = 4.0 / 3.0 * kPi * r_ * r_ * r_ - removed_volume * 2 * a_ / n;
  }
  bool smooth() const override { return false; }

  std::vector<Vec3> feature_points(double spacing) const override {
    const double s = spacing / transform_.scale;
    std::vector<Vec3> pts;
    const auto arc = [&](double rho, double from, double to, bool ends, auto point) {
      const int n = std::max(1, int(std::ceil(rho * (to - from) / s - 1e-9)));
      for (int k = ends ? 0 : 1; k <= (ends ? n : n - 1); ++k)
        pts.push_back(transform_.apply(point(from + (to - from) * k / n)));
    };
    // The walls' rims, from corner to corner under the ceiling: y = rho cos(t) <= b.
    const double t0 = std::acos(b_ / wall_rho_);
    for (const double sx : {-a_, a_})
      arc(wall_rho_, t0, 2 * kPi - t0, true, [&](double t) {
        return Vec3{sx, wall_rho_ * std::cos(t), wall_rho_ * std::sin(t)};
      });
    // The ceiling's rims, x = rho cos(t) in [-a, a], on either side of z = 0.
    const double c0 = std::acos(a_ / ceiling_rho_);
    for (const double sz : {-1.0, 1.0})
      arc(ceiling_rho_, c0, kPi - c0, false, [&](double t) {
        return Vec3{ceiling_rho_ * std::cos(t), b_, sz * ceiling_rho_ * std::sin(t)};
      });
    // The slot's two inner edges, x = +-a, y = b.
    for (const double sx : {-a_, a_})
      arc(1.0, -corner_z_, corner_z_, false, [&](double z) { return Vec3{sx, b_, z}; });
    return pts;
  }

 protected:
  double local_signed_distance(Vec3 p) const override {
    const double dx = std::fabs(p.x) - a_, dy = p.y - b_;
    const double slot = std::hypot(std::max(dx, 0.0), std::max(dy, 0.0)) +
                        std::min(std::max(dx, dy), 0.0);  // the slot's, infinite below and in z
    return std::max(norm(p) - r_, -slot);
  }
  double local_area() const override { return sphere_area_ + 2 * wall_area_ + ceiling_area_; }
  double local_volume() const override { return volume_; }
  Vec3 local_half_extent() const override { return {r_, r_, r_}; }
  SurfacePoint local_sample(Rng& rng) const override {
    for (;;) {
      const double pick = rng.uniform(0, local_area());
      if (pick < sphere_area_) {  // Archimedes, as Sphere's, but outside the slot
        const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 2 * kPi);
        const double s = std::sqrt(std::max(0.0, 1 - z * z));
        const Vec3 n{s * std::cos(phi), s * std::sin(phi), z};
        if (std::fabs(r_ * n.x) < a_ && r_ * n.y < b_) continue;
        return {r_ * n, n};
      }
      if (pick < sphere_area_ + 2 * wall_area_) {  // a wall, facing into the slot
        const double y = rng.uniform(-wall_rho_, b_), z = rng.uniform(-wall_rho_, wall_rho_);
        if (y * y + z * z > wall_rho_ * wall_rho_) continue;
        const double side = pick < sphere_area_ + wall_area_ ? -1 : 1;
        return {{side * a_, y, z}, {-side, 0, 0}};
      }
      const double x = rng.uniform(-a_, a_), z = rng.uniform(-ceiling_rho_, ceiling_rho_);
      if (x * x + z * z > ceiling_rho_ * ceiling_rho_) continue;
      return {{x, b_, z}, {0, -1, 0}};  // the ceiling, facing down into the slot
    }
  }

 private:
  // The integral of 2 sqrt(rho^2 - y^2) dy up to y (|y| <= rho): a disk's area below y,
  // less its lower half's.
  static double chord_integral(double rho, double y) {
    return y * std::sqrt(std::max(rho * rho - y * y, 0.0)) + rho * rho * std::asin(y / rho);
  }
  // The area of the disk of radius rho about the origin below the line y = b.
  static double disk_below(double rho, double b) {
    if (b <= -rho) return 0;
    return chord_integral(rho, std::min(b, rho)) - chord_integral(rho, -rho);
  }

  double r_, a_, b_;
  double wall_rho_, ceiling_rho_, corner_z_;
  double sphere_area_, wall_area_, ceiling_area_, volume_;
};

// A gear: a star-shaped toothed outline in the xy plane, extruded along z over a thickness,
// with a round hole along its axis. Each of the n teeth spans one period P = 2 pi / n: a
// root arc (radius root) over [-P/4, P/4], a straight flank up to the tip radius over
// [P/4, 0.35 P], a tip arc over [0.35 P, 0.65 P], a flank down over [0.65 P, 0.75 P].
class Gear final : public Solid {
 public:
  Gear(int teeth, double root, double tip, double hole, double thickness, Transform t)
      : Solid(t), n_(teeth), root_(root), tip_(tip), hole_(hole), half_(0.5 * thickness) {
    period_ = 2 * kPi / n_;
    // One period's outline from angle -P/4: the root arc and the tip arc, each cut into kArc
    // chords, their end points corners; the flanks join them, the falling one ending at the
    // next period's first point.
    constexpr int kArc = 12;
    auto arc = [&](double r, double a0, double a1) {
      for (int k = 0; k <= kArc; ++k) {
        const double a = a0 + (a1 - a0) * k / kArc;
        period_points_.push_back({r * std::cos(a), r * std::sin(a), 0});
        period_angles_.push_back(a);
        period_sharp_.push_back(k == 0 || k == kArc);
      }
    };
    arc(root_, -0.25 * period_, 0.25 * period_);
    arc(tip_, 0.35 * period_, 0.65 * period_);
    for (int k = 0; k < n_; ++k) {
      const Transform turn{{}, {0, 0, k * period_ * 180 / kPi}, 1.0};
      for (size_t i = 0; i < period_points_.size(); ++i) {
        outline_.push_back(turn.rotate(period_points_[i]));
        sharp_.push_back(period_sharp_[i]);
      }
    }
    // Shoelace area and perimeter of the outline.
    double twice_area = 0;
    perimeter_ = 0;
    for (size_t i = 0; i < outline_.size(); ++i) {
      const Vec3 a = outline_[i], b = outline_[(i + 1) % outline_.size()];
      twice_area += a.x * b.y - b.x * a.y;
      perimeter_ += norm(b - a);
    }
    region_area_ = 0.5 * twice_area - kPi * hole_ * hole_;
  }
  bool smooth() const override { return false; }
  std::optional<int64_t> euler_characteristic() const override { return 0; }  // the axle hole

  std::vector<Vec3> feature_points(double spacing) const override {
    std::vector<Vec3> pts;
    const double s = spacing / transform_.scale;           // in local units
    auto segment = [&](Vec3 a, Vec3 b, bool with_start) {  // evenly spaced, at most s apart
      const int m = std::max(1, int(std::ceil(norm(b - a) / s - 1e-9)));
      for (int k = with_start ? 0 : 1; k < m; ++k)
        pts.push_back(transform_.apply(a + (double(k) / m) * (b - a)));
    };
    // Between consecutive corners of the outline, along its polyline, at both rims.
    const size_t V = outline_.size();
    std::vector<size_t> corners;
    for (size_t i = 0; i < V; ++i)
      if (sharp_[i]) corners.push_back(i);
    for (double z : {-half_, half_})
      for (size_t c = 0; c < corners.size(); ++c) {
        const size_t from = corners[c], to = corners[(c + 1) % corners.size()];
        double length = 0;
        for (size_t i = from; i != to; i = (i + 1) % V)
          length += norm(outline_[(i + 1) % V] - outline_[i]);
        const int m = std::max(1, int(std::ceil(length / s - 1e-9)));
        // Points at arc lengths k * length / m along the polyline from this corner.
        size_t i = from;
        double walked = 0;
        for (int k = 0; k < m; ++k) {
          const double target = length * k / m;
          while (walked + norm(outline_[(i + 1) % V] - outline_[i]) < target) {
            walked += norm(outline_[(i + 1) % V] - outline_[i]);
            i = (i + 1) % V;
          }
          const Vec3 a = outline_[i], b = outline_[(i + 1) % V];
          const double f = (target - walked) / norm(b - a);
          pts.push_back(transform_.apply(a + f * (b - a) + Vec3{0, 0, z}));
        }
      }
    // The vertical edges at the corners, and the hole's two rims.
    for (size_t c : corners) {
      const Vec3 p = outline_[c];
      segment(p + Vec3{0, 0, -half_}, p + Vec3{0, 0, half_}, false);
    }
    const int m = std::max(3, int(std::ceil(2 * kPi * hole_ / s)));
    for (double z : {-half_, half_})
      for (int k = 0; k < m; ++k) {
        const double a = 2 * kPi * k / m;
        pts.push_back(transform_.apply({hole_ * std::cos(a), hole_ * std::sin(a), z}));
      }
    return pts;
  }

 protected:
  double local_signed_distance(Vec3 p) const override {
    // 2D: the outline's signed distance (sign from the polar radius, the outline being
    // star-shaped), cut by the hole; then the exact extrusion along z.
    const double r = std::hypot(p.x, p.y);
    double angle = std::atan2(p.y, p.x);
    const double k = std::floor((angle + 0.25 * period_) / period_);
    angle -= k * period_;  // now in [-P/4, 3P/4): compare with one period and its neighbors
    const Vec3 q{r * std::cos(angle), r * std::sin(angle), 0};
    double d = INFINITY;
    const size_t m = period_points_.size();
    for (int turn = -1; turn <= 1; ++turn) {
      const double c = std::cos(turn * period_), s = std::sin(turn * period_);
      for (size_t i = 0; i < m; ++i) {
        const Vec3 a0 = period_points_[i];
        const Vec3 b0 = period_point(i + 1);
        const Vec3 a{c * a0.x - s * a0.y, s * a0.x + c * a0.y, 0};
        const Vec3 b{c * b0.x - s * b0.y, s * b0.x + c * b0.y, 0};
        const Vec3 ab = b - a;
        const double t = std::clamp(dot(q - a, ab) / dot(ab, ab), 0.0, 1.0);
        d = std::min(d, norm(q - (a + t * ab)));
      }
    }
    const double outline = r < outline_radius(angle) ? -d : d;
    const double d2 = std::max(outline, hole_ - r);
    const double dz = std::fabs(p.z) - half_;
    return std::min(std::max(d2, dz), 0.0) + std::hypot(std::max(d2, 0.0), std::max(dz, 0.0));
  }
  double local_area() const override {
    return 2 * region_area_ + perimeter_ * 2 * half_ + 2 * kPi * hole_ * 2 * half_;
  }
  double local_volume() const override { return region_area_ * 2 * half_; }
  Vec3 local_half_extent() const override { return {tip_, tip_, half_}; }
  SurfacePoint local_sample(Rng& rng) const override {
    const double faces = 2 * region_area_, wall = perimeter_ * 2 * half_;
    const double pick = rng.uniform(0, local_area());
    if (pick < faces) {  // top or bottom: uniform in the tip disk, kept inside the region
      for (;;) {
        const double r = tip_ * std::sqrt(rng.uniform()), a = rng.uniform(0, 2 * kPi);
        const double reduced = a - std::floor((a + 0.25 * period_) / period_) * period_;
        if (r <= hole_ || r >= outline_radius(reduced)) continue;
        const double z = rng.uniform() < 0.5 ? -half_ : half_;
        return {{r * std::cos(a), r * std::sin(a), z}, {0, 0, z > 0 ? 1.0 : -1.0}};
      }
    }
    const double z = rng.uniform(-half_, half_);
    if (pick < faces + wall) {  // the toothed wall: uniform in arc length
      double at = rng.uniform(0, perimeter_);
      size_t i = 0;
      while (at > norm(outline_[(i + 1) % outline_.size()] - outline_[i])) {
        at -= norm(outline_[(i + 1) % outline_.size()] - outline_[i]);
        ++i;
      }
      const Vec3 a = outline_[i], b = outline_[(i + 1) % outline_.size()];
      const Vec3 p = a + (at / norm(b - a)) * (b - a);
      const Vec3 n = normalized(Vec3{b.y - a.y, a.x - b.x, 0});  // outline is counterclockwise
      return {p + Vec3{0, 0, z}, n};
    }
    const double a = rng.uniform(0, 2 * kPi);  // the hole's wall, facing the axis
    return {{hole_ * std::cos(a), hole_ * std::sin(a), z}, {-std::cos(a), -std::sin(a), 0}};
  }

 private:
  // The outline point i of a period, i = size() being the next period's first point.
  Vec3 period_point(size_t i) const {
    if (i < period_points_.size()) return period_points_[i];
    const double a = 0.75 * period_;
    return {root_ * std::cos(a), root_ * std::sin(a), 0};
  }
  // Polar radius of the outline polygon at an angle reduced to [-P/4, 3P/4): where the ray
  // at that angle crosses the outline's segment spanning it.
  double outline_radius(double angle) const {
    const size_t i = size_t(std::upper_bound(period_angles_.begin(), period_angles_.end(), angle) -
                            period_angles_.begin());
    const Vec3 A = period_point(i == 0 ? 0 : i - 1), B = period_point(i == 0 ? 1 : i);
    const Vec3 dir{std::cos(angle), std::sin(angle), 0}, e = B - A;
    // Solve t dir = A + s e for t with 2D cross products.
    return (A.x * e.y - A.y * e.x) / (dir.x * e.y - dir.y * e.x);
  }

  int n_;
  double root_, tip_, hole_, half_, period_ = 0;
  std::vector<Vec3> period_points_;    // one period's outline points, counterclockwise
  std::vector<double> period_angles_;  // their polar angles, increasing
  std::vector<bool> period_sharp_;
  std::vector<Vec3> outline_;  // the whole outline, counterclockwise
  std::vector<bool> sharp_;    // whether each outline point is a corner
  double perimeter_ = 0, region_area_ = 0;
};

}  // namespace

Rotation::Rotation(Vec3 deg) {
  const double rx = deg.x * kPi / 180, ry = deg.y * kPi / 180, rz = deg.z * kPi / 180;
  cx_ = std::cos(rx), sx_ = std::sin(rx), cy_ = std::cos(ry), sy_ = std::sin(ry);
  cz_ = std::cos(rz), sz_ = std::sin(rz);
}

Vec3 Rotation::apply(Vec3 v) const {
  v = {v.x, cx_ * v.y - sx_ * v.z, sx_ * v.y + cx_ * v.z};
  v = {cy_ * v.x + sy_ * v.z, v.y, -sy_ * v.x + cy_ * v.z};
  return {cz_ * v.x - sz_ * v.y, sz_ * v.x + cz_ * v.y, v.z};
}

Vec3 Rotation::inverse(Vec3 v) const {
  v = {cz_ * v.x + sz_ * v.y, -sz_ * v.x + cz_ * v.y, v.z};
  v = {cy_ * v.x - sy_ * v.z, v.y, sy_ * v.x + cy_ * v.z};
  return {v.x, cx_ * v.y + sx_ * v.z, -sx_ * v.y + cx_ * v.z};
}

Vec3 Transform::rotate(Vec3 v) const { return Rotation(rotate_deg).apply(v); }
Vec3 Transform::apply(Vec3 local) const { return translate + scale * rotate(local); }
Vec3 Transform::apply_inverse(Vec3 world) const {
  return Rotation(rotate_deg).inverse(world - translate) / scale;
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
  return {transform_.translate + transform_.scale * rotation_.apply(s.position),
          normalized(rotation_.apply(s.normal))};
}

std::unique_ptr<Solid> make_sphere(double radius, Transform t) {
  return std::make_unique<Sphere>(radius, t);
}
std::unique_ptr<Solid> make_box(Vec3 size, Transform t) { return std::make_unique<Box>(size, t); }
std::unique_ptr<Solid> make_torus(double major_radius, double minor_radius, Transform t) {
  return std::make_unique<Torus>(major_radius, minor_radius, t);
}
std::unique_ptr<Solid> make_gear(int teeth, double root_radius, double tip_radius,
                                 double hole_radius, double thickness, Transform t) {
  return std::make_unique<Gear>(teeth, root_radius, tip_radius, hole_radius, thickness, t);
}
std::unique_ptr<Solid> make_slotted_sphere(double radius, double slot_width, double slot_depth,
                                           Transform t) {
  return std::make_unique<SlottedSphere>(radius, slot_width, slot_depth, t);
}
std::unique_ptr<Solid> make_capsule(double length, double radius, Transform t) {
  return std::make_unique<Capsule>(Vec3{0, 0, -0.5 * length}, Vec3{0, 0, 0.5 * length}, radius, t);
}
std::unique_ptr<Solid> make_y(double arm_length, double radius, double blend, Transform t) {
  // A stem down the -y axis and two arms 35 degrees either side of +y, meeting at the origin.
  const double a = 35 * kPi / 180;
  std::vector<std::unique_ptr<Solid>> parts;
  for (const Vec3 end :
       {Vec3{0, -arm_length, 0}, Vec3{-arm_length * std::sin(a), arm_length * std::cos(a), 0},
        Vec3{arm_length * std::sin(a), arm_length * std::cos(a), 0}})
    parts.push_back(std::make_unique<Capsule>(Vec3{}, end, radius, Transform{}));
  return std::make_unique<SmoothUnion>(std::move(parts), blend, t);
}

}  // namespace ddmesh
