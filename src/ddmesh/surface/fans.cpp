#include "ddmesh/surface/fans.hpp"

#include <algorithm>
#include <numeric>

#include "ddmesh/core/bucket_sort.hpp"
#include "ddmesh/core/chunked.hpp"

namespace ddmesh {

namespace {

// The number of fans among the links [first, last) of one corner: the components of the graph
// whose nodes are the link edges' ends (`ends`, each once; `fan`, their union-find forest). A
// corner has a handful of links: up to kSmall of them an end's place is found by a linear
// search, else in the sorted ends.
size_t fans_of(std::vector<CornerLink>::const_iterator first,
               std::vector<CornerLink>::const_iterator last, std::vector<uint32_t>& ends,
               std::vector<uint32_t>& fan) {
  constexpr ptrdiff_t kSmall = 16;
  const bool small = last - first <= kSmall;
  ends.clear();
  for (auto l = first; l != last; ++l)
    for (uint32_t e : {l->a, l->b})
      if (!small || std::find(ends.begin(), ends.end(), e) == ends.end()) ends.push_back(e);
  if (!small) {
    std::sort(ends.begin(), ends.end());
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  }
  const auto at = [&](uint32_t e) {
    return uint32_t((small ? std::find(ends.begin(), ends.end(), e)
                           : std::lower_bound(ends.begin(), ends.end(), e)) -
                    ends.begin());
  };
  fan.resize(ends.size());
  std::iota(fan.begin(), fan.end(), 0u);
  for (auto l = first; l != last; ++l) fan[find_root(fan, at(l->a))] = find_root(fan, at(l->b));
  size_t fans = 0;
  for (uint32_t e = 0; e < fan.size(); ++e) fans += find_root(fan, e) == e;
  return fans;
}

// The pinched keys of the corner vertices [begin, end), appended to `out` in order.
void pinched_in(const GroupedLinks& g, size_t begin, size_t end, std::vector<uint64_t>& out) {
  std::vector<uint32_t> ends, fan;  // fans_of's scratch
  for (size_t v = begin; v < end; ++v) {
    const auto first = g.links.cbegin() + g.start[v], last = g.links.cbegin() + g.start[v + 1];
    for (auto i = first; i != last;) {
      auto j = i;
      while (j != last && j->key == i->key) ++j;
      if (fans_of(i, j, ends, fan) > 1) out.push_back(i->key);
      i = j;
    }
  }
}

// The overfull edges of the corner vertices [begin, end) to higher vertices, appended to
// `out` in order: a key's link edges that end at b are its faces at edge (v, b). Each end's
// count is found by a linear search of the key's few ends (fans_of's kSmall links), else in
// their sorted list.
void overfull_in(const GroupedLinks& g, size_t begin, size_t end,
                 std::vector<std::pair<uint32_t, uint32_t>>& out) {
  constexpr ptrdiff_t kSmall = 16;
  std::vector<std::pair<uint32_t, uint32_t>> ends;  // (end, links at it)
  std::vector<uint32_t> sorted;
  for (size_t v = begin; v < end; ++v) {
    const size_t before = out.size();
    const auto first = g.links.cbegin() + g.start[v], last = g.links.cbegin() + g.start[v + 1];
    for (auto i = first; i != last;) {
      auto j = i;
      while (j != last && j->key == i->key) ++j;
      if (j - i <= kSmall) {
        ends.clear();
        for (auto l = i; l != j; ++l)
          for (uint32_t e : {l->a, l->b}) {
            auto at = ends.begin();
            while (at != ends.end() && at->first != e) ++at;
            if (at == ends.end())
              ends.emplace_back(e, 1);
            else
              ++at->second;
          }
        for (const auto& [e, links] : ends)
          if (links > 2 && e > v) out.emplace_back(uint32_t(v), e);
      } else {
        sorted.clear();
        for (auto l = i; l != j; ++l) sorted.push_back(l->a), sorted.push_back(l->b);
        std::sort(sorted.begin(), sorted.end());
        for (size_t k = 0; k + 2 < sorted.size(); ++k)
          if (sorted[k] > v && sorted[k + 2] == sorted[k] && (k == 0 || sorted[k - 1] != sorted[k]))
            out.emplace_back(uint32_t(v), sorted[k]);
      }
      i = j;
    }
    if (out.size() - before > 1) {  // in order, and once when several keys have it
      std::sort(out.begin() + ptrdiff_t(before), out.end());
      out.erase(std::unique(out.begin() + ptrdiff_t(before), out.end()), out.end());
    }
  }
}

}  // namespace

GroupedLinks group_links(std::vector<CornerLink> links, size_t vertex_count, int threads) {
  GroupedLinks g;
  g.start = bucket_sort(
      links, vertex_count, [](const CornerLink& l) { return l.key >> 32; },
      [](const CornerLink& x, const CornerLink& y) { return x.key < y.key; }, threads);
  g.links = std::move(links);
  return g;
}

std::vector<uint64_t> pinched_keys(const GroupedLinks& g, int threads) {
  return collect_in_order<uint64_t>(g.start.size() - 1, threads,
                                    [&](size_t begin, size_t end, std::vector<uint64_t>& out) {
                                      pinched_in(g, begin, end, out);
                                    });
}

std::vector<std::pair<uint32_t, uint32_t>> overfull_edges(const GroupedLinks& g, int threads) {
  return collect_in_order<std::pair<uint32_t, uint32_t>>(
      g.start.size() - 1, threads,
      [&](size_t begin, size_t end, std::vector<std::pair<uint32_t, uint32_t>>& out) {
        overfull_in(g, begin, end, out);
      });
}

}  // namespace ddmesh
