#include "ddmesh/io/checkpoint.hpp"

#include <cstring>

#include "ddmesh/core/error.hpp"
#include "ddmesh/core/random.hpp"

namespace ddmesh {

namespace {

constexpr char kMagic[8] = {'D', 'D', 'M', 'E', 'S', 'H', 'C', 'K'};
constexpr uint32_t kVersion = 2;  // 2: the motion's state

// A 64-bit hash of bytes: mix64 over 8-byte words, then the tail and the length.
uint64_t hash_bytes(const char* data, size_t n) {
  uint64_t h = 0x243f6a8885a308d3ull;
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t w;
    std::memcpy(&w, data + i, 8);
    h = mix64(h ^ w);
  }
  uint64_t tail = 0;
  std::memcpy(&tail, data + i, n - i);
  return mix64(mix64(h ^ tail) ^ n);
}

class Writer {
 public:
  template <typename T>
  void value(const T& v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <typename T>
  void array(const std::vector<T>& v) {
    value(uint64_t(v.size()));
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(const std::string& bytes, size_t end, const std::string& origin)
      : bytes_(bytes), end_(end), origin_(origin) {}
  template <typename T>
  T value() {
    T v;
    take(&v, sizeof v);
    return v;
  }
  template <typename T>
  std::vector<T> array() {
    const uint64_t n = value<uint64_t>();
    if (n > (end_ - at_) / sizeof(T)) fail("truncated");
    std::vector<T> v(n);
    take(v.data(), n * sizeof(T));
    return v;
  }
  bool done() const { return at_ == end_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(origin_ + ": not a usable ddmesh checkpoint: " + what);
  }

 private:
  void take(void* out, size_t n) {
    if (n > end_ - at_) fail("truncated");
    if (n > 0) std::memcpy(out, bytes_.data() + at_, n);  // an empty array's data() may be null
    at_ += n;
  }
  const std::string& bytes_;
  size_t at_ = 0, end_;
  const std::string& origin_;
};

}  // namespace

uint64_t scene_fingerprint(const std::string& scene_json) {
  return hash_bytes(scene_json.data(), scene_json.size());
}

uint64_t cells_hash(const TetMesh& mesh) {
  return hash_bytes(reinterpret_cast<const char*>(mesh.cells.data()),
                    mesh.cells.size() * sizeof(mesh.cells[0]));
}

std::string encode_checkpoint(const Checkpoint& c) {
  Writer w;
  w.bytes().append(kMagic, sizeof kMagic);
  w.value(kVersion);
  w.value(c.scene_hash);
  w.value(c.frame);
  w.value(c.next_id);
  c.points.for_each_array([&](const auto& a) { w.array(a); });
  w.array(c.previous);
  w.array(c.labels);
  w.value(c.cells_hash);
  w.array(c.lattice_home);
  w.array(c.totals);
  w.array(std::vector<char>(c.motion_state.begin(), c.motion_state.end()));
  w.value(hash_bytes(w.bytes().data(), w.bytes().size()));
  return std::move(w.bytes());
}

Checkpoint decode_checkpoint(const std::string& bytes, const std::string& origin) {
  if (bytes.size() < sizeof kMagic + sizeof kVersion + sizeof(uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw InputError(origin + ": not a ddmesh checkpoint");
  const size_t body = bytes.size() - sizeof(uint64_t);
  Reader r(bytes, body, origin);
  r.value<std::array<char, 8>>();
  if (const uint32_t version = r.value<uint32_t>(); version != kVersion)
    r.fail("format version " + std::to_string(version) + ", this ddmesh reads " +
           std::to_string(kVersion));
  uint64_t stored;
  std::memcpy(&stored, bytes.data() + body, sizeof stored);
  if (stored != hash_bytes(bytes.data(), body)) r.fail("checksum mismatch (the file is damaged)");
  Checkpoint c;
  c.scene_hash = r.value<uint64_t>();
  c.frame = r.value<int32_t>();
  c.next_id = r.value<uint64_t>();
  c.points.for_each_array(
      [&](auto& a) { a = r.array<typename std::decay_t<decltype(a)>::value_type>(); });
  c.previous = r.array<Vec3>();
  c.labels = r.array<Label>();
  c.cells_hash = r.value<uint64_t>();
  c.lattice_home = r.array<Vec3>();
  c.totals = r.array<double>();
  const std::vector<char> state = r.array<char>();
  c.motion_state.assign(state.begin(), state.end());
  if (!r.done() || !c.points.consistent() || c.previous.size() != c.points.size() || c.frame < 0)
    r.fail("inconsistent contents");
  return c;
}

}  // namespace ddmesh
