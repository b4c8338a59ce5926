#include "ddmesh/surface/fans.hpp"

#include <algorithm>
#include <numeric>

#include "ddmesh/bucket_sort.hpp"

namespace ddmesh {

// The links are grouped by corner vertex, then by key.
std::vector<uint64_t> pinched_keys(std::vector<CornerLink> links, size_t vertex_count) {
  const std::vector<uint32_t> start = bucket_sort(
      links, vertex_count, [](const CornerLink& l) { return l.key >> 32; },
      [](const CornerLink& x, const CornerLink& y) { return x.key < y.key; });
  std::vector<uint64_t> out;
  std::vector<uint32_t> ends, fan;
  for (size_t v = 0; v < vertex_count; ++v) {
    const auto first = links.begin() + start[v], last = links.begin() + start[v + 1];
    for (auto i = first; i != last;) {
      auto j = i;
      ends.clear();
      for (; j != last && j->key == i->key; ++j) {
        ends.push_back(j->a);
        ends.push_back(j->b);
      }
      std::sort(ends.begin(), ends.end());
      ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
      fan.resize(ends.size());
      std::iota(fan.begin(), fan.end(), 0u);
      auto at = [&](uint32_t e) {
        return uint32_t(std::lower_bound(ends.begin(), ends.end(), e) - ends.begin());
      };
      for (auto k = i; k != j; ++k) fan[find_root(fan, at(k->a))] = find_root(fan, at(k->b));
      size_t fans = 0;
      for (uint32_t e = 0; e < fan.size(); ++e) fans += find_root(fan, e) == e;
      if (fans > 1) out.push_back(i->key);
      i = j;
    }
  }
  return out;
}

}  // namespace ddmesh
