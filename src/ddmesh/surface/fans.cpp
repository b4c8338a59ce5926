#include "ddmesh/surface/fans.hpp"

#include <algorithm>
#include <numeric>

namespace ddmesh {

// The links are grouped by corner vertex with a counting sort, then by key.
std::vector<uint64_t> pinched_keys(const std::vector<CornerLink>& links, size_t vertex_count) {
  std::vector<uint32_t> start(vertex_count + 1, 0);
  for (const CornerLink& l : links) ++start[(l.key >> 32) + 1];
  for (size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<CornerLink> grouped(links.size());
  {
    std::vector<uint32_t> next(start.begin(), start.end() - 1);
    for (const CornerLink& l : links) grouped[next[l.key >> 32]++] = l;
  }
  std::vector<uint64_t> out;
  std::vector<uint32_t> ends, fan;
  for (size_t v = 0; v < vertex_count; ++v) {
    const auto first = grouped.begin() + start[v], last = grouped.begin() + start[v + 1];
    std::sort(first, last, [](const CornerLink& x, const CornerLink& y) { return x.key < y.key; });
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
