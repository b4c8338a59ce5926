#include "ddmesh/surface/repair.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "ddmesh/core/chunked.hpp"
#include "ddmesh/core/geometry.hpp"
#include "ddmesh/surface/extraction.hpp"
#include "ddmesh/surface/fans.hpp"

namespace ddmesh {

namespace {

// The corners of every surface face, keyed by their vertex and the material of the face's cell:
// vertex << 32 | material.
std::vector<CornerLink> corner_links(const TetMesh& mesh, int threads) {
  return collect_in_order<CornerLink>(
      mesh.size(), threads, [&](size_t begin, size_t end, std::vector<CornerLink>& out) {
        for (size_t c = begin; c < end; ++c)
          for_each_surface_face_of(mesh, c, [&](Label m, const auto& t, Label) {
            for (int k = 0; k < 3; ++k)
              out.push_back({uint64_t(t[k]) << 32 | uint32_t(m), t[(k + 1) % 3], t[(k + 2) % 3]});
          });
      });
}

// Surface edges of every material with more than two faces, as (low vertex, high vertex).
std::vector<std::pair<uint32_t, uint32_t>> nonmanifold_edges(const TetMesh& mesh,
                                                             size_t vertex_count, int threads) {
  return overfull_edges(group_links(corner_links(mesh, threads), vertex_count, threads), threads);
}

// The cells around edge (a, b) in cyclic order, starting from `first` (which has both); -1
// stands for the outside where the ring reaches the hull (then the ring starts there).
std::vector<int32_t> edge_ring(const TetMesh& mesh, uint32_t a, uint32_t b, int32_t first) {
  // The two faces of cell c around the edge are opposite its two other vertices.
  auto others = [&](int32_t c) {
    std::array<int, 2> o{};
    int k = 0;
    for (int i = 0; i < 4; ++i)
      if (mesh.cells[c][i] != a && mesh.cells[c][i] != b) o[k++] = i;
    return o;
  };
  auto walk = [&](int32_t from, int side, std::vector<int32_t>& ring) {
    int32_t prev = from, cur = mesh.neighbors[from][others(from)[side]];
    for (size_t steps = 0; cur >= 0 && cur != from && steps < mesh.size(); ++steps) {
      ring.push_back(cur);
      const auto o = others(cur);
      const int32_t next0 = mesh.neighbors[cur][o[0]], next1 = mesh.neighbors[cur][o[1]];
      const int32_t next = next0 == prev ? next1 : next0;
      prev = cur;
      cur = next;
    }
    return cur;  // `from` when the ring closed, -1 at the hull
  };
  std::vector<int32_t> ring{first};
  if (walk(first, 0, ring) >= 0) return ring;
  std::vector<int32_t> back;  // the hull was reached: the other way round from `first`
  walk(first, 1, back);
  std::vector<int32_t> out{-1};
  out.insert(out.end(), back.rbegin(), back.rend());
  out.insert(out.end(), ring.begin(), ring.end());
  return out;
}

// Relabels the cheapest run around one edge so that material m's cells there form fewer fans.
// A cell is relabeled at most once (`touched`), so that two edges cannot undo each other's
// repair forever. Returns the number of cells relabeled (0 when m has one fan or none).
size_t mend_ring(const std::vector<Vec3>& positions, TetMesh& mesh,
                 const std::vector<int32_t>& ring, Label m, std::vector<uint8_t>& touched) {
  const size_t n = ring.size();
  auto label = [&](size_t i) { return ring[i % n] < 0 ? kAir : mesh.labels[ring[i % n]]; };
  auto volume = [&](int32_t c) {
    // The outside, and a cell relabeled before, cannot be relabeled.
    if (c < 0 || touched[c]) return double(INFINITY);
    const auto& v = mesh.cells[c];
    return std::abs(
        signed_volume({positions[v[0]], positions[v[1]], positions[v[2]], positions[v[3]]}));
  };
  size_t start = 0;  // begin at a change from not-m to m, so that runs do not wrap
  while (start < n && !(label(start) == m && label(start + n - 1) != m)) ++start;
  if (start == n) return 0;
  struct Run {
    size_t begin, length;
    bool is_m;
    double volume;
  };
  std::vector<Run> runs;
  for (size_t i = 0; i < n; ++i) {
    const bool is_m = label(start + i) == m;
    if (runs.empty() || runs.back().is_m != is_m) runs.push_back({start + i, 0, is_m, 0.0});
    runs.back().length++;
    runs.back().volume += volume(ring[(start + i) % n]);
  }
  size_t fans = 0;
  for (const Run& r : runs) fans += r.is_m;
  if (fans < 2) return 0;
  const Run* cheapest = &runs[0];
  for (const Run& r : runs)
    if (r.volume < cheapest->volume) cheapest = &r;
  if (!std::isfinite(cheapest->volume)) return 0;
  const Label to = cheapest->is_m ? label(cheapest->begin + n - 1) : m;
  for (size_t i = 0; i < cheapest->length; ++i) {
    const int32_t c = ring[(cheapest->begin + i) % n];
    mesh.labels[c] = to;
    touched[c] = 1;
  }
  return cheapest->length;
}

// repair_nonmanifold_edges' rounds, the first one's edges given.
size_t mend_nonmanifold_edges(const std::vector<Vec3>& positions, TetMesh& mesh, int max_rounds,
                              int threads, std::vector<std::pair<uint32_t, uint32_t>> edges) {
  size_t changed = 0;
  std::vector<uint8_t> touched(mesh.size(), 0);
  for (int round = 0; round < max_rounds; ++round) {
    if (round > 0) edges = nonmanifold_edges(mesh, positions.size(), threads);
    if (edges.empty()) break;
    // The first cell of each edge, found in one pass over the cells: (edge, cell) in cell order.
    const auto cells_of = collect_in_order<std::pair<size_t, int32_t>>(
        mesh.size(), threads,
        [&](size_t begin, size_t end, std::vector<std::pair<size_t, int32_t>>& out) {
          for (size_t c = begin; c < end; ++c) {
            const auto& v = mesh.cells[c];
            for (int i = 0; i < 4; ++i)
              for (int j = i + 1; j < 4; ++j) {
                const std::pair<uint32_t, uint32_t> e{std::min(v[i], v[j]), std::max(v[i], v[j])};
                const auto it = std::lower_bound(edges.begin(), edges.end(), e);
                if (it != edges.end() && *it == e) out.emplace_back(it - edges.begin(), int32_t(c));
              }
          }
        });
    std::vector<int32_t> first(edges.size(), -1);
    for (const auto& [e, c] : cells_of)
      if (first[e] < 0) first[e] = c;
    size_t round_changed = 0;
    for (size_t e = 0; e < edges.size(); ++e) {
      const auto ring = edge_ring(mesh, edges[e].first, edges[e].second, first[e]);
      std::vector<Label> materials;
      for (int32_t c : ring)
        if (c >= 0 && mesh.labels[c] != kAir) materials.push_back(mesh.labels[c]);
      std::sort(materials.begin(), materials.end());
      materials.erase(std::unique(materials.begin(), materials.end()), materials.end());
      for (Label m : materials) round_changed += mend_ring(positions, mesh, ring, m, touched);
    }
    changed += round_changed;
    if (!round_changed) break;
  }
  return changed;
}

}  // namespace

size_t repair_nonmanifold_edges(const std::vector<Vec3>& positions, TetMesh& mesh, int max_rounds,
                                int threads) {
  return mend_nonmanifold_edges(positions, mesh, max_rounds, threads,
                                nonmanifold_edges(mesh, positions.size(), threads));
}

namespace {

// Where material m pinches at vertex v, relabels the piece of least volume of v's star (its
// cells, `star`), so that the pieces around it merge: an m piece takes the label across from
// it, any other piece becomes m. The star's cells are in pieces joined across the faces at v
// when both are m or both are not. Leaves a star on the hull alone, and a cell relabeled
// before (`touched`). `local` (#cells) is scratch: it maps the star's cells to their index in
// `star`. Returns the number of cells relabeled.
size_t mend_star(const std::vector<Vec3>& positions, TetMesh& mesh,
                 const std::vector<int32_t>& star, uint32_t v, Label m,
                 std::vector<uint32_t>& local, std::vector<uint8_t>& touched) {
  // A cell across a face at v has v, so it is in the star: `local` has its index.
  for (size_t i = 0; i < star.size(); ++i) local[star[i]] = uint32_t(i);
  std::vector<uint32_t> piece(star.size());
  std::iota(piece.begin(), piece.end(), 0u);
  bool on_hull = false;
  for (size_t i = 0; i < star.size(); ++i)
    for (int f = 0; f < 4; ++f) {
      if (mesh.cells[star[i]][f] == v) continue;  // the face opposite v
      const int32_t d = mesh.neighbors[star[i]][f];
      if (d < 0) {
        on_hull = true;
        continue;
      }
      if ((mesh.labels[star[i]] == m) == (mesh.labels[d] == m))
        piece[find_root(piece, local[d])] = find_root(piece, uint32_t(i));
    }
  if (on_hull) return 0;  // the outside is part of the star: left alone
  std::vector<double> volume(star.size(), 0.0);
  size_t m_pieces = 0, other_pieces = 0;
  for (size_t i = 0; i < star.size(); ++i) {
    const auto& c = mesh.cells[star[i]];
    const uint32_t r = find_root(piece, uint32_t(i));
    volume[r] += touched[star[i]] ? INFINITY
                                  : std::abs(signed_volume({positions[c[0]], positions[c[1]],
                                                            positions[c[2]], positions[c[3]]}));
    if (r == i) (mesh.labels[star[i]] == m ? m_pieces : other_pieces)++;
  }
  if (m_pieces < 2 && other_pieces < 2) return 0;  // mended by an earlier relabeling
  size_t cheapest = star.size();
  for (size_t i = 0; i < star.size(); ++i)
    if (find_root(piece, uint32_t(i)) == i && std::isfinite(volume[i]) &&
        (cheapest == star.size() || volume[i] < volume[cheapest]))
      cheapest = i;
  if (cheapest == star.size()) return 0;
  Label to = m;  // an m piece takes the label of a cell next to it
  for (size_t i = 0; i < star.size() && to == m && mesh.labels[star[cheapest]] == m; ++i)
    if (find_root(piece, uint32_t(i)) == cheapest)
      for (int f = 0; f < 4; ++f) {
        const int32_t d = mesh.neighbors[star[i]][f];
        if (mesh.cells[star[i]][f] != v && mesh.labels[d] != m) to = mesh.labels[d];
      }
  size_t changed = 0;
  for (size_t i = 0; i < star.size(); ++i)
    if (find_root(piece, uint32_t(i)) == cheapest) {
      mesh.labels[star[i]] = to;
      touched[star[i]] = 1;
      ++changed;
    }
  return changed;
}

// repair_pinched_vertices' rounds, the first one's pinched keys given.
size_t mend_pinched_vertices(const std::vector<Vec3>& positions, TetMesh& mesh, int max_rounds,
                             int threads, std::vector<uint64_t> pinched) {
  size_t changed = 0;
  std::vector<uint8_t> touched(mesh.size(), 0);
  std::vector<uint32_t> local;  // mend_star's scratch, allocated at the first pinch
  for (int round = 0; round < max_rounds; ++round) {
    if (round > 0) pinched = pinched_keys(corner_links(mesh, threads), positions.size(), threads);
    if (pinched.empty()) break;
    local.resize(mesh.size());
    // The star of each pinched vertex (its cells), found in one pass over the cells: (vertex,
    // cell) in cell order.
    std::vector<uint32_t> vertices;
    for (uint64_t k : pinched) vertices.push_back(uint32_t(k >> 32));
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    const auto in_stars = collect_in_order<std::pair<size_t, int32_t>>(
        mesh.size(), threads,
        [&](size_t begin, size_t end, std::vector<std::pair<size_t, int32_t>>& out) {
          for (size_t c = begin; c < end; ++c)
            for (uint32_t v : mesh.cells[c]) {
              const auto it = std::lower_bound(vertices.begin(), vertices.end(), v);
              if (it != vertices.end() && *it == v)
                out.emplace_back(it - vertices.begin(), int32_t(c));
            }
        });
    std::vector<std::vector<int32_t>> stars(vertices.size());
    for (const auto& [v, c] : in_stars) stars[v].push_back(c);
    size_t round_changed = 0;
    for (uint64_t key : pinched) {
      const uint32_t v = uint32_t(key >> 32);
      const auto& star =
          stars[std::lower_bound(vertices.begin(), vertices.end(), v) - vertices.begin()];
      round_changed += mend_star(positions, mesh, star, v, Label(uint32_t(key)), local, touched);
    }
    changed += round_changed;
    if (!round_changed) break;
  }
  return changed;
}

}  // namespace

size_t repair_pinched_vertices(const std::vector<Vec3>& positions, TetMesh& mesh, int max_rounds,
                               int threads) {
  return mend_pinched_vertices(
      positions, mesh, max_rounds, threads,
      pinched_keys(corner_links(mesh, threads), positions.size(), threads));
}

size_t repair_surface(const std::vector<Vec3>& positions, TetMesh& mesh, int threads) {
  constexpr int kRounds = 8;
  // One grouping of the corners gives both first rounds' defects while no cell has changed
  // (most frames have neither).
  const GroupedLinks g = group_links(corner_links(mesh, threads), positions.size(), threads);
  size_t changed =
      mend_nonmanifold_edges(positions, mesh, kRounds, threads, overfull_edges(g, threads));
  std::vector<uint64_t> pinched =
      changed ? pinched_keys(corner_links(mesh, threads), positions.size(), threads)
              : pinched_keys(g, threads);
  if (const size_t pinches =
          mend_pinched_vertices(positions, mesh, kRounds, threads, std::move(pinched)))
    changed += pinches + repair_nonmanifold_edges(positions, mesh, kRounds, threads);
  return changed;
}

namespace {

// The cells with a face on a surface: a neighbor of another label (the hull counts as air).
std::vector<uint32_t> surface_cells(const TetMesh& mesh, int threads) {
  return collect_in_order<uint32_t>(mesh.size(), threads,
                                    [&](size_t begin, size_t end, std::vector<uint32_t>& out) {
                                      for (size_t c = begin; c < end; ++c)
                                        for (int32_t o : mesh.neighbors[c])
                                          if ((o < 0 ? kAir : mesh.labels[o]) != mesh.labels[c]) {
                                            out.push_back(uint32_t(c));
                                            break;
                                          }
                                    });
}

}  // namespace

size_t remove_shards(TetMesh& mesh, size_t min_faces, int threads) {
  // A piece is searched from each surface cell not yet seen, and the search stops as soon as
  // it has min_faces faces or meets a cell seen before of its label (a piece that stopped:
  // pieces searched to the end are closed): a shard is small, so the search costs about the
  // cells near the surfaces, not every cell.
  struct Piece {
    Label label, to;      // to: the label most of its boundary has across it
    size_t faces, begin;  // its cells are cells[begin, the next piece's begin)
  };
  std::vector<uint32_t> search(mesh.size(), 0);  // the search that reached each cell, from 1
  std::vector<uint32_t> cells, stack;
  std::vector<Piece> small;
  std::set<Label> large;                         // labels with a piece of min_faces faces or more
  std::vector<std::pair<Label, size_t>> across;  // faces across to each label (a piece has few)
  uint32_t searches = 0;
  for (uint32_t seed : surface_cells(mesh, threads)) {
    if (search[seed]) continue;
    const uint32_t id = ++searches;
    const Label label = mesh.labels[seed];
    const size_t begin = cells.size();
    size_t faces = 0;
    bool is_large = false;
    search[seed] = id;
    stack.assign(1, seed);
    across.clear();
    while (!stack.empty() && !is_large) {
      const uint32_t c = stack.back();
      stack.pop_back();
      cells.push_back(c);
      for (int i = 0; i < 4; ++i) {
        const int32_t o = mesh.neighbors[c][i];
        const Label other = o < 0 ? kAir : mesh.labels[o];
        if (other != label) {
          ++faces;
          auto a = across.begin();
          while (a != across.end() && a->first != other) ++a;
          if (a == across.end())
            across.emplace_back(other, 1);
          else
            ++a->second;
        } else if (o >= 0 && !search[o]) {
          search[o] = id;
          stack.push_back(uint32_t(o));
        } else if (o >= 0 && search[o] != id) {
          is_large = true;  // reached by a search that stopped: part of a large piece
        }
      }
      is_large = is_large || faces >= min_faces;
    }
    if (is_large) {
      large.insert(label);
      cells.resize(begin);  // their search stays set: they are cells of a large piece
      continue;
    }
    Label to = kAir;  // of the labels with the most faces, the least
    size_t most = 0;
    for (const auto& [l, count] : across)
      if (count > most || (count == most && l < to)) most = count, to = l;
    small.push_back({label, to, faces, begin});
  }
  // A label's largest piece stays: of labels without a large piece, the first of most faces.
  std::map<Label, size_t> kept;
  for (size_t i = 0; i < small.size(); ++i)
    if (!large.count(small[i].label)) {
      const auto [it, first] = kept.try_emplace(small[i].label, i);
      if (!first && small[it->second].faces < small[i].faces) it->second = i;
    }
  size_t relabeled = 0;
  for (size_t i = 0; i < small.size(); ++i) {
    const auto k = kept.find(small[i].label);
    if (k != kept.end() && k->second == i) continue;
    const size_t end = i + 1 < small.size() ? small[i + 1].begin : cells.size();
    for (size_t j = small[i].begin; j < end; ++j) mesh.labels[cells[j]] = small[i].to;
    relabeled += end - small[i].begin;
  }
  return relabeled;
}

namespace {

// A tetrahedron's least altitude: 3 V / the area of its largest face.
double thickness(const std::array<Vec3, 4>& p) {
  double largest = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3 a = p[(i + 1) % 4], b = p[(i + 2) % 4], d = p[(i + 3) % 4];
    largest = std::max(largest, 0.5 * norm(cross(b - a, d - a)));
  }
  return largest > 0 ? 3 * std::fabs(signed_volume(p)) / largest : 0;
}

}  // namespace

size_t close_thin_air(const std::vector<Vec3>& positions, const std::vector<Vec3>& previous,
                      const std::vector<uint8_t>& flags, TetMesh& mesh, double max_thickness,
                      int threads) {
  size_t relabeled = 0;
  for (uint32_t c : surface_cells(mesh, threads)) {  // an air cell beside two material cells is one
    if (mesh.labels[c] != kAir) continue;
    const auto& t = mesh.cells[c];
    if ((flags[t[0]] | flags[t[1]] | flags[t[2]] | flags[t[3]]) & kLatticePoint) continue;
    Label material = kAir;
    int same = 0;
    for (int i = 0; i < 4 && same < 2; ++i) {
      const int32_t o = mesh.neighbors[c][i];
      if (o < 0 || mesh.labels[o] == kAir) continue;
      if (material == kAir || mesh.labels[o] == material) material = mesh.labels[o], ++same;
    }
    if (same < 2) continue;
    const double now =
        thickness({positions[t[0]], positions[t[1]], positions[t[2]], positions[t[3]]});
    if (!(now < max_thickness)) continue;
    if (!(now < thickness({previous[t[0]], previous[t[1]], previous[t[2]], previous[t[3]]})))
      continue;  // a gap that opens (a tear) is left to open
    mesh.labels[c] = material;
    ++relabeled;
  }
  return relabeled;
}

}  // namespace ddmesh
