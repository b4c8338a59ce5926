// ddmesh: seeded randomness that does not depend on thread count or iteration order.
#pragma once

#include <cstdint>

namespace ddmesh {

// SplitMix64 finalizer (Steele, Lea & Flood 2014): a well-mixed 64-bit hash.
inline uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// A uniform double in [0, 1) from a hash of (a, b, c).
inline double hash_uniform(uint64_t a, uint64_t b, uint64_t c) {
  return double(mix64(mix64(mix64(a) ^ b) ^ c) >> 11) * 0x1.0p-53;
}

// A small sequential generator (SplitMix64) for sampling.
struct Rng {
  uint64_t state;
  explicit Rng(uint64_t seed) : state(seed) {}
  uint64_t next() {
    const uint64_t r = mix64(state);  // mix64 adds the golden-ratio increment itself
    state += 0x9e3779b97f4a7c15ull;
    return r;
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

}  // namespace ddmesh
