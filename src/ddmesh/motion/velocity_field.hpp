// ddmesh: motion along an analytic velocity field, the standard tests of surface trackers:
//   enright   Enright, Fedkiw, Ferziger & Mitchell (2002)'s 3D deformation (after LeVeque 1996)
//   vortex    LeVeque (1996)'s single vortex, in the xy plane, uniform along z
//   rotation  Zalesak (1979)'s solid-body rotation about the z axis through (0.5, 0.5)
// Each is defined on the unit cube and, but for the rotation, reverses at t = T/2 (its
// cos(pi t / T) factor), so that a shape comes back to where it started at t = T.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ddmesh/motion/motion.hpp"
#include "ddmesh/scene/scene.hpp"

namespace ddmesh {

enum class Field { kEnright, kVortex, kRotation };

struct VelocityFieldParams {
  Field field = Field::kEnright;
  double period = 3;  // T: a deformation reverses at T/2; the rotation turns once in T
  double dt = 0.01;   // time a frame
  int substeps = 2;   // RK4 steps a frame
};

// The field's velocity at p and time t.
Vec3 field_velocity(const VelocityFieldParams& p, Vec3 x, double t);

// The position at t1 of the path through x at t0: `steps` classical Runge-Kutta steps.
Vec3 integrate_path(const VelocityFieldParams& p, Vec3 x, double t0, double t1, int steps);

// The largest speed of the field anywhere in the unit cube at any time (for the step limit).
double field_max_speed(const VelocityFieldParams& p);

// Frame k's points from frame k-1's: every object point (the interior lattice's too) follows
// the field from t = (k-1) dt to k dt by RK4; air lattice points stay. A part [from, to] of
// the frame is the path from (k-1+from) dt to (k-1+to) dt, in that share of the RK4 steps
// (at least one).
class VelocityFieldMotion final : public Motion {
 public:
  explicit VelocityFieldMotion(VelocityFieldParams params) : p_(params) {}
  MovedPoints advance(const MotionInput& input) override;
  bool divisible() const override { return true; }

 private:
  VelocityFieldParams p_;
};

// The names of the fields, in the order of Field.
const std::vector<std::string>& field_names();

// The field of a "velocity_field" motion JSON, read with `r`:
//   {"type": "velocity_field", "field": "enright" | "vortex" | "rotation",
//    "period": T (default 3), "dt": time a frame (default T / the scene's frames),
//    "substeps": RK4 steps a frame (default 2)}
VelocityFieldParams velocity_field_params(const Scene& scene, const JsonReader& r);
// The "velocity_field" motion from the scene's motion JSON.
std::unique_ptr<Motion> make_velocity_field_motion(const Scene& scene, const JsonReader& r);

}  // namespace ddmesh
