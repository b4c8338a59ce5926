#include "ddmesh/surface/fans.hpp"

#include <algorithm>
#include <numeric>

#include "ddmesh/bucket_sort.hpp"

namespace ddmesh {

namespace {

// The number of fans among the links [first, last) of one corner: the components of the graph
// whose nodes are the link edges' ends. A corner has a handful of links: up to kSmall of them
// the ends are found by a linear search in a small array, else by a sorted list.
size_t fans_of(std::vector<CornerLink>::const_iterator first,
               std::vector<CornerLink>::const_iterator last, std::vector<uint32_t>& ends,
               std::vector<uint32_t>& fan) {
  constexpr size_t kSmall = 16;
  if (size_t(last - first) <= kSmall) {
    uint32_t end[2 * kSmall], parent[2 * kSmall];
    size_t m = 0;
    const auto at = [&](uint32_t e) {
      size_t k = 0;
      while (k < m && end[k] != e) ++k;
      if (k == m) end[m] = e, parent[m] = uint32_t(m), ++m;
      return uint32_t(k);
    };
    const auto root = [&](uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (auto l = first; l != last; ++l) {
      const uint32_t a = at(l->a), b = at(l->b);
      parent[root(a)] = root(b);
    }
    size_t fans = 0;
    for (uint32_t e = 0; e < m; ++e) fans += root(e) == e;
    return fans;
  }
  ends.clear();
  for (auto l = first; l != last; ++l) ends.push_back(l->a), ends.push_back(l->b);
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  fan.resize(ends.size());
  std::iota(fan.begin(), fan.end(), 0u);
  auto at = [&](uint32_t e) {
    return uint32_t(std::lower_bound(ends.begin(), ends.end(), e) - ends.begin());
  };
  for (auto l = first; l != last; ++l) fan[find_root(fan, at(l->a))] = find_root(fan, at(l->b));
  size_t fans = 0;
  for (uint32_t e = 0; e < fan.size(); ++e) fans += find_root(fan, e) == e;
  return fans;
}

}  // namespace

// The links are grouped by corner vertex, then by key.
std::vector<uint64_t> pinched_keys(std::vector<CornerLink> links, size_t vertex_count) {
  const std::vector<uint32_t> start = bucket_sort(
      links, vertex_count, [](const CornerLink& l) { return l.key >> 32; },
      [](const CornerLink& x, const CornerLink& y) { return x.key < y.key; });
  std::vector<uint64_t> out;
  std::vector<uint32_t> ends, fan;
  for (size_t v = 0; v < vertex_count; ++v) {
    const auto first = links.cbegin() + start[v], last = links.cbegin() + start[v + 1];
    for (auto i = first; i != last;) {
      auto j = i;
      while (j != last && j->key == i->key) ++j;
      if (fans_of(i, j, ends, fan) > 1) out.push_back(i->key);
      i = j;
    }
  }
  return out;
}

}  // namespace ddmesh
