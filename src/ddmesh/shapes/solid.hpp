// ddmesh: implicit solids (sphere, box, torus) placed in the scene by a similarity transform.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ddmesh/core/random.hpp"
#include "ddmesh/core/vec3.hpp"

namespace ddmesh {

// R = Rz * Ry * Rx (rotate about x first), angles in degrees, its sines and cosines computed
// once (a solid's every distance and a rigid motion's every point use the same R).
class Rotation {
 public:
  explicit Rotation(Vec3 deg);
  Vec3 apply(Vec3 v) const;    // R v
  Vec3 inverse(Vec3 v) const;  // R^T v

 private:
  double cx_, sx_, cy_, sy_, cz_, sz_;
};

// world = translate + scale * R * local, R the Rotation of rotate_deg.
struct Transform {
  Vec3 translate;
  Vec3 rotate_deg;
  double scale = 1.0;

  Vec3 apply(Vec3 local) const;
  Vec3 apply_inverse(Vec3 world) const;
  Vec3 rotate(Vec3 v) const;  // R v, for directions
};

// A point of a solid's surface with its outward unit normal.
struct SurfacePoint {
  Vec3 position, normal;
};

// A solid given by a signed distance in its own frame (negative inside).
class Solid {
 public:
  explicit Solid(Transform transform) : transform_(transform), rotation_(transform.rotate_deg) {}
  virtual ~Solid() = default;

  double signed_distance(Vec3 world) const {
    return transform_.scale * local_signed_distance(local_point(world));
  }
  bool contains(Vec3 world) const { return local_contains(local_point(world)); }
  double area() const { return transform_.scale * transform_.scale * local_area(); }
  double volume() const { return std::pow(transform_.scale, 3) * local_volume(); }
  std::array<Vec3, 2> bounding_box() const;  // world axis-aligned bounds
  // A point drawn uniformly by area on the surface.
  SurfacePoint sample_surface(Rng& rng) const;
  // Points on sharp edges and corners, at most `spacing` apart along each edge (world).
  virtual std::vector<Vec3> feature_points(double /*spacing*/) const { return {}; }
  // Whether the surface is smooth (curved); smooth surfaces get perturbed samples.
  virtual bool smooth() const { return true; }
  // V - E + F of the surface: 2 per piece minus 2 per handle (a sphere 2, a torus 0); none
  // when unknown (a self-intersecting mesh bounds the union of its parts, whose topology the
  // mesh's own V - E + F does not tell).
  virtual std::optional<int64_t> euler_characteristic() const { return 2; }
  const Transform& transform() const { return transform_; }

 protected:
  virtual double local_signed_distance(Vec3 p) const = 0;
  // Whether p is inside; a solid whose sign is cheaper than its distance says so here.
  virtual bool local_contains(Vec3 p) const { return local_signed_distance(p) < 0; }
  virtual double local_area() const = 0;
  virtual double local_volume() const = 0;
  virtual Vec3 local_half_extent() const = 0;  // local bounds are [-e, e]
  virtual SurfacePoint local_sample(Rng& rng) const = 0;

  Transform transform_;

 private:
  // transform_.apply_inverse(world), through the rotation computed once.
  Vec3 local_point(Vec3 world) const {
    return rotation_.inverse(world - transform_.translate) / transform_.scale;
  }

  Rotation rotation_;
};

// Sphere of a radius, centered at the local origin.
std::unique_ptr<Solid> make_sphere(double radius, Transform t);
// Axis-aligned box of a size (full edge lengths), centered at the local origin.
std::unique_ptr<Solid> make_box(Vec3 size, Transform t);
// Zalesak's slotted sphere: a sphere of a radius with a slot of slot_width along x, cut from
// the sphere's bottom (-y) up to slot_depth above it, through the whole sphere along z. Its
// slot's rims are sharp. Needs slot_width / 2 < radius, slot_depth in (0, 2 radius), and
// the slot's inner edges inside the sphere.
std::unique_ptr<Solid> make_slotted_sphere(double radius, double slot_width, double slot_depth,
                                           Transform t);
// Torus around the local z axis: ring of major_radius in the xy plane, tube of minor_radius.
std::unique_ptr<Solid> make_torus(double major_radius, double minor_radius, Transform t);
// Gear around the local z axis: `teeth` trapezoidal teeth between root_radius and
// tip_radius, extruded over `thickness` (z in [-thickness/2, thickness/2]), with a round
// hole of hole_radius through its axle. Its rims, tooth corners and hole rims are sharp.
std::unique_ptr<Solid> make_gear(int teeth, double root_radius, double tip_radius,
                                 double hole_radius, double thickness, Transform t);
// Capsule along the local z axis: a cylinder of a length and radius capped by half spheres.
std::unique_ptr<Solid> make_capsule(double length, double radius, Transform t);
// The thesis' Y: three capsule branches of arm_length and radius from the local origin (a
// stem down -y, two arms 35 degrees either side of +y, in the xy plane), blended where they
// meet by a smooth minimum of width `blend`.
std::unique_ptr<Solid> make_y(double arm_length, double radius, double blend, Transform t);

}  // namespace ddmesh
