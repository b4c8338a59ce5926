// ddmesh: spheroidal weathering (Tychonievich & Jones 2010; thesis chapter 4.1): surface
// points move inward at a rate driven by the surface's mean curvature over durability.
#pragma once

#include <vector>

#include "ddmesh/motion/motion.hpp"
#include "ddmesh/scene/scene.hpp"

namespace ddmesh {

enum class WeatheringMode {
  kErode,      // drive = max(H, 0) / d: convex parts wear away, the volume shrinks
  kNormalize,  // drive = (H - mean H) / d: toward constant mean curvature, volume kept
};

// Durability d of a point, fixed when it is born and carried with it: its object's
// `durability` (1 unless the scene says), times, for "noise", a seeded value-noise field
// over frame 0's positions with features `noise_scale` across, between noise_min and noise_max.
struct DurabilityField {
  bool noise = false;
  double noise_scale = 0.5, noise_min = 0.3, noise_max = 1.0;
  uint64_t seed = 1;
  double at(Vec3 p) const;  // the noise factor at p (1 without noise)
};

struct WeatheringParams {
  WeatheringMode mode = WeatheringMode::kNormalize;
  double rate = 0.2;  // move of the point with the largest |drive| a frame, in units of h
  int smoothing = 2;  // passes of averaging H over each vertex's one-ring
  double spacing = 0.05;
  DurabilityField durability;
  std::vector<double> object_durability;  // per scene object
};

// Per frame: on each material's surface, the mean curvature H of every vertex that touches
// air (vertex_curvature, Meyer et al. 2003), averaged `smoothing` times over one-rings (the
// raw H of a sampled surface has outliers ~1/h, a few slivers or a corner, 3 to 6 times its
// 99th percentile, which would set everyone else's pace); drive = the mode's term over the vertex's
// durability; each such vertex moves by -rate h drive / max|drive| along its outward normal
// (max over the whole frame), so that no point moves more than rate h (at most h / 2). A
// vertex on several surfaces moves by the mean of their moves. Other points stay.
class WeatheringMotion final : public Motion {
 public:
  explicit WeatheringMotion(WeatheringParams params) : p_(std::move(params)) {}
  void initialize(PointSet& points) override;
  MovedPoints advance(const MotionInput& input) override;

 private:
  WeatheringParams p_;
};

// The "weathering" motion from the scene's motion JSON.
std::unique_ptr<Motion> make_weathering_motion(const Scene& scene, const JsonReader& r);

}  // namespace ddmesh
