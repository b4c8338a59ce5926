#include "ddmesh/motion/rigid.hpp"

#include <cstring>

#include "ddmesh/random.hpp"

namespace ddmesh {

namespace {

// A point drawn uniformly in the unit ball by rejection, from a hash of (seed, frame, id).
Vec3 ball_point(uint64_t seed, uint64_t frame, uint64_t id) {
  for (uint64_t attempt = 0;; ++attempt) {
    const uint64_t key = mix64(seed ^ (frame << 32)) ^ attempt;
    const Vec3 p{2 * hash_uniform(key, id, 0) - 1, 2 * hash_uniform(key, id, 1) - 1,
                 2 * hash_uniform(key, id, 2) - 1};
    if (dot(p, p) <= 1) return p;
  }
}

uint64_t position_key(Vec3 p) {
  uint64_t b[3];
  std::memcpy(b, &p, sizeof b);
  return mix64(mix64(mix64(b[0]) ^ b[1]) ^ b[2]);
}

// Rotation matrices, to raise the per-frame rotation to the power k.
struct Mat3 {
  double m[3][3];
  Vec3 operator*(Vec3 v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  Mat3 operator*(const Mat3& b) const {
    Mat3 r{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) r.m[i][j] += m[i][k] * b.m[k][j];
    return r;
  }
  Mat3 transposed() const {
    Mat3 r{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = m[j][i];
    return r;
  }
  static Mat3 of(const Transform& rotation) {  // columns: the rotated unit vectors
    Mat3 r{};
    for (int j = 0; j < 3; ++j) {
      Vec3 e;
      e[j] = 1;
      const Vec3 c = rotation.rotate(e);
      for (int i = 0; i < 3; ++i) r.m[i][j] = c[i];
    }
    return r;
  }
};

Mat3 power(Mat3 base, int k) {
  Mat3 r{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  for (; k > 0; k >>= 1, base = base * base)
    if (k & 1) r = r * base;
  return r;
}

}  // namespace

Vec3 RigidMotion::jitter_offset(int frame, uint64_t id) const {
  if (p_.jitter <= 0 || frame <= 0) return {};
  return p_.jitter * ball_point(p_.seed, uint64_t(frame), id);
}

bool RigidMotion::lattice_point_clear(Vec3 p, int k) const {
  // Where p was in frame 0 relative to the moving solids: p_0 = R^-k (p - center - k t) + center.
  const Mat3 inverse = power(Mat3::of(Transform{{}, p_.rotate_deg_per_frame, 1.0}), k).transposed();
  const Vec3 p0 = inverse * (p - p_.center - double(k) * p_.translate_per_frame) + p_.center;
  for (size_t o = 0; o < p_.objects->size(); ++o) {
    const Vec3 q = o < p_.moves_object.size() && p_.moves_object[o] ? p0 : p;
    if ((*p_.objects)[o].solid->signed_distance(q) <= p_.lattice_clearance) return false;
  }
  return true;
}

MovedPoints RigidMotion::advance(const Frame& frame, int index) {
  const PointSet& in = frame.points;
  if (p_.objects && lattice_home_.empty())
    for (size_t v = 0; v < in.size(); ++v)
      if (in.flags[v] & kLatticePoint) {
        home_slot_[position_key(in.positions[v])] = lattice_home_.size();
        lattice_home_.push_back(in.positions[v]);
      }

  const Transform rotation{{}, p_.rotate_deg_per_frame, 1.0};
  const Vec3 c = p_.center + double(index - 1) * p_.translate_per_frame;
  MovedPoints out;
  std::vector<bool> present(lattice_home_.size(), false);
  for (size_t v = 0; v < in.size(); ++v) {
    Vec3 p = in.positions[v];
    if (in.flags[v] & kLatticePoint) {
      const auto slot = home_slot_.find(position_key(p));
      if (slot != home_slot_.end()) {
        present[slot->second] = true;
        if (!lattice_point_clear(p, index)) continue;  // a moving solid came too close
      }
    } else if (const int32_t o = in.object[v];
               o >= 0 && size_t(o) < p_.moves_object.size() && p_.moves_object[o]) {
      // Undo the previous frame's jitter, move rigidly, add this frame's.
      p -= jitter_offset(index - 1, in.ids[v]);
      p = rotation.rotate(p - c) + c + p_.translate_per_frame + jitter_offset(index, in.ids[v]);
    }
    out.points.push_back(p, in.ids[v], in.object[v], in.flags[v]);
    out.previous.push_back(in.positions[v]);
  }
  for (size_t s = 0; s < lattice_home_.size(); ++s)
    if (!present[s] && lattice_point_clear(lattice_home_[s], index)) {
      out.points.push_back(lattice_home_[s], kNewId, -1, kLatticePoint);
      out.previous.push_back(lattice_home_[s]);
    }
  return out;
}

}  // namespace ddmesh
