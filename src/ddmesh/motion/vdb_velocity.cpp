#include "ddmesh/motion/vdb_velocity.hpp"

#include <cstdio>
#include <filesystem>

#include "ddmesh/core/error.hpp"

namespace ddmesh {

std::string vdb_frame_path(const std::string& path, int frame) {
  const size_t first = path.find('#');
  if (first == std::string::npos) return path;
  const size_t last = path.find_first_not_of('#', first);
  const size_t width = (last == std::string::npos ? path.size() : last) - first;
  char number[32];
  std::snprintf(number, sizeof number, "%0*d", int(width), frame);
  return path.substr(0, first) + number + path.substr(first + width);
}

VdbVelocityMotion::VdbVelocityMotion(VdbVelocityParams params) : p_(std::move(params)) {
  grid_of(0);
}

const VelocityGrid& VdbVelocityMotion::grid_of(int frame) {
  const std::string path = vdb_frame_path(p_.path, frame);
  if (!grid_ || (grid_frame_ != frame && path != vdb_frame_path(p_.path, grid_frame_))) {
    grid_ = VelocityGrid::read(path, p_.grid);
    grid_frame_ = frame;
  }
  return *grid_;
}

MovedPoints VdbVelocityMotion::advance(const MotionInput& input) {
  const PointSet& in = input.frame.points;
  const VelocityGrid& grid = grid_of(input.index - 1);
  std::vector<uint32_t> moving;  // the points that follow the grid
  std::vector<Vec3> x;
  for (uint32_t v = 0; v < in.size(); ++v)
    if (!(in.flags[v] & kLatticePoint)) moving.push_back(v), x.push_back(in.positions[v]);
  // Classical RK4 in a field steady over the frame, all points a stage at a time.
  const double h = 1.0 / (p_.frame_rate * p_.substeps);
  const auto along = [&](const std::vector<Vec3>& k, double s) {
    std::vector<Vec3> y(x.size());
    for (size_t i = 0; i < x.size(); ++i) y[i] = x[i] + s * k[i];
    return y;
  };
  for (int step = 0; step < p_.substeps; ++step) {
    const std::vector<Vec3> k1 = grid.sample(x), k2 = grid.sample(along(k1, 0.5 * h)),
                            k3 = grid.sample(along(k2, 0.5 * h)), k4 = grid.sample(along(k3, h));
    for (size_t i = 0; i < x.size(); ++i) x[i] += (h / 6) * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  MovedPoints out;
  out.points.for_each_array([&](auto& a) { a.reserve(in.size()); });
  out.previous.reserve(in.size());
  size_t next = 0;
  for (uint32_t v = 0; v < in.size(); ++v)
    keep_point(out, in, v, next < moving.size() && moving[next] == v ? x[next++] : in.positions[v]);
  return out;
}

std::unique_ptr<Motion> make_vdb_velocity_motion(const Scene& scene, const JsonReader& r) {
  r.only_keys({"type", "path", "grid", "frame_rate", "substeps"});
  VdbVelocityParams p;
  p.path = r.string("path", "");
  if (p.path.empty()) r.fail("path", "missing: the .vdb file, or a sequence as vel.####.vdb");
  if (!scene.base_dir.empty() && std::filesystem::path(p.path).is_relative())
    p.path = (std::filesystem::path(scene.base_dir) / p.path).string();
  p.grid = r.string("grid", p.grid);
  p.frame_rate = r.positive("frame_rate", scene.frame_rate);
  p.substeps = int(r.integer("substeps", p.substeps, 1, 1000));
  try {
    return std::make_unique<VdbVelocityMotion>(std::move(p));
  } catch (const InputError& e) {
    r.fail("path", e.what());
  }
}

}  // namespace ddmesh
