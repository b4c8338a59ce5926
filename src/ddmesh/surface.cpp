#include "ddmesh/surface.hpp"

#include <algorithm>
#include <numeric>

#include "ddmesh/geometry.hpp"

namespace ddmesh {

namespace {

// Calls face(m, corners, across) for every surface face of every material cell: its material,
// its three vertices oriented outwards, and the label across it (air for the hull).
template <typename Face>
void for_each_surface_face(const TetMesh& mesh, Face face) {
  for (size_t c = 0; c < mesh.size(); ++c) {
    const Label m = mesh.labels[c];
    if (m == kAir) continue;
    for (int i = 0; i < 4; ++i) {
      const int32_t n = mesh.neighbors[c][i];
      if (n >= 0 && mesh.labels[n] == m) continue;
      const auto& v = mesh.cells[c];
      const auto& f = kOutwardFace[i];
      face(m, std::array<uint32_t, 3>{v[f[0]], v[f[1]], v[f[2]]}, n >= 0 ? mesh.labels[n] : kAir);
    }
  }
}

}  // namespace

std::vector<MaterialSurface> material_surfaces(const TetMesh& mesh) {
  std::map<Label, MaterialSurface> by_material;
  for_each_surface_face(mesh, [&](Label m, const std::array<uint32_t, 3>& corners, Label across) {
    MaterialSurface& s = by_material[m];
    s.faces.push_back(corners);
    s.across.push_back(across);
  });
  std::vector<MaterialSurface> out;
  for (auto& [m, s] : by_material) {
    s.material = m;
    // Renumber the frame's vertex indices into the surface's own 0..#SV-1.
    for (const auto& f : s.faces) s.vertices.insert(s.vertices.end(), f.begin(), f.end());
    std::sort(s.vertices.begin(), s.vertices.end());
    s.vertices.erase(std::unique(s.vertices.begin(), s.vertices.end()), s.vertices.end());
    for (auto& f : s.faces)
      for (auto& v : f)
        v = uint32_t(std::lower_bound(s.vertices.begin(), s.vertices.end(), v) -
                     s.vertices.begin());
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<VertexClass> classify_vertices(const TetMesh& mesh, size_t vertex_count) {
  constexpr Label kUnseen = -1;
  std::vector<Label> first(vertex_count, kUnseen);
  std::vector<uint8_t> mixed(vertex_count, 0);
  auto see = [&](uint32_t v, Label l) {
    if (first[v] == kUnseen)
      first[v] = l;
    else if (first[v] != l)
      mixed[v] = 1;
  };
  for (size_t c = 0; c < mesh.size(); ++c)
    for (int i = 0; i < 4; ++i) {
      see(mesh.cells[c][i], mesh.labels[c]);
      if (mesh.neighbors[c][i] < 0)  // a hull face: its vertices also touch the outside air
        for (int k : kOutwardFace[i]) see(mesh.cells[c][k], kAir);
    }
  std::vector<VertexClass> out(vertex_count, VertexClass::kAirOnly);
  for (size_t v = 0; v < vertex_count; ++v)
    out[v] = mixed[v] ? VertexClass::kBorder
                      : (first[v] > kAir ? VertexClass::kFloater : VertexClass::kAirOnly);
  return out;
}

namespace {

// Surface edges of every material with more than two faces, as (low vertex, high vertex).
std::vector<std::pair<uint32_t, uint32_t>> nonmanifold_edges(const TetMesh& mesh) {
  std::vector<std::array<uint32_t, 3>> edges;  // low, high, material
  for_each_surface_face(mesh, [&](Label m, const std::array<uint32_t, 3>& corners, Label) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = corners[k], b = corners[(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), uint32_t(m)});
    }
  });
  std::sort(edges.begin(), edges.end());
  std::vector<std::pair<uint32_t, uint32_t>> out;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i > 2) out.emplace_back(edges[i][0], edges[i][1]);
    i = j;
  }
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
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

}  // namespace

size_t repair_nonmanifold_edges(const std::vector<Vec3>& positions, TetMesh& mesh, int max_rounds) {
  size_t changed = 0;
  std::vector<uint8_t> touched(mesh.size(), 0);
  for (int round = 0; round < max_rounds; ++round) {
    const auto edges = nonmanifold_edges(mesh);
    if (edges.empty()) break;
    // A cell of each edge, found in one pass over the cells.
    std::vector<int32_t> first(edges.size(), -1);
    for (size_t c = 0; c < mesh.size(); ++c) {
      const auto& v = mesh.cells[c];
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
          const std::pair<uint32_t, uint32_t> e{std::min(v[i], v[j]), std::max(v[i], v[j])};
          const auto it = std::lower_bound(edges.begin(), edges.end(), e);
          if (it != edges.end() && *it == e && first[it - edges.begin()] < 0)
            first[it - edges.begin()] = int32_t(c);
        }
    }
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

namespace {

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// A surface face seen from one of its corners: a and b are the ends of the face's edge
// opposite the corner (its link edge).
struct Link {
  uint64_t key;  // corner vertex << 32 | what else tells surfaces apart (a material)
  uint32_t a, b;
};

// The keys around which the faces form two or more fans: faces that share an edge at the
// corner share an end of their link edges. The links are grouped by corner vertex (below
// `vertex_count`) with a counting sort, then by key.
std::vector<uint64_t> pinched_keys(const std::vector<Link>& links, size_t vertex_count) {
  std::vector<uint32_t> start(vertex_count + 1, 0);
  for (const Link& l : links) ++start[(l.key >> 32) + 1];
  for (size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<Link> grouped(links.size());
  {
    std::vector<uint32_t> next(start.begin(), start.end() - 1);
    for (const Link& l : links) grouped[next[l.key >> 32]++] = l;
  }
  std::vector<uint64_t> out;
  std::vector<uint32_t> ends, fan;
  for (size_t v = 0; v < vertex_count; ++v) {
    const auto first = grouped.begin() + start[v], last = grouped.begin() + start[v + 1];
    std::sort(first, last, [](const Link& x, const Link& y) { return x.key < y.key; });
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

}  // namespace

size_t repair_pinched_vertices(const std::vector<Vec3>& positions, TetMesh& mesh, int max_rounds) {
  size_t changed = 0;
  std::vector<uint8_t> touched(mesh.size(), 0);
  for (int round = 0; round < max_rounds; ++round) {
    std::vector<Link> links;  // key: vertex << 32 | material
    for_each_surface_face(mesh, [&](Label m, const std::array<uint32_t, 3>& t, Label) {
      for (int k = 0; k < 3; ++k)
        links.push_back({uint64_t(t[k]) << 32 | uint32_t(m), t[(k + 1) % 3], t[(k + 2) % 3]});
    });
    const std::vector<uint64_t> pinched = pinched_keys(links, positions.size());
    if (pinched.empty()) break;
    // The star of each pinched vertex (its cells), found in one pass over the cells.
    std::vector<uint32_t> vertices;
    for (uint64_t k : pinched) vertices.push_back(uint32_t(k >> 32));
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    std::vector<std::vector<int32_t>> stars(vertices.size());
    for (size_t c = 0; c < mesh.size(); ++c)
      for (uint32_t v : mesh.cells[c]) {
        const auto it = std::lower_bound(vertices.begin(), vertices.end(), v);
        if (it != vertices.end() && *it == v) stars[it - vertices.begin()].push_back(int32_t(c));
      }
    size_t round_changed = 0;
    for (uint64_t key : pinched) {
      const uint32_t v = uint32_t(key >> 32);
      const Label m = Label(uint32_t(key));
      const auto& star =
          stars[std::lower_bound(vertices.begin(), vertices.end(), v) - vertices.begin()];
      // Pieces of the star: cells joined across the faces at v when both are m or both not.
      auto index = [&](int32_t c) {
        return uint32_t(std::find(star.begin(), star.end(), c) - star.begin());
      };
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
            piece[find_root(piece, index(d))] = find_root(piece, uint32_t(i));
        }
      if (on_hull) continue;  // the outside is part of the star: left alone
      // Relabel the piece of least volume (m to the label across from it, the rest to m):
      // it merges the pieces around it; a cell relabeled before is not relabeled again.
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
      if (m_pieces < 2 && other_pieces < 2) continue;  // mended by an earlier relabeling
      size_t cheapest = star.size();
      for (size_t i = 0; i < star.size(); ++i)
        if (find_root(piece, uint32_t(i)) == i && std::isfinite(volume[i]) &&
            (cheapest == star.size() || volume[i] < volume[cheapest]))
          cheapest = i;
      if (cheapest == star.size()) continue;
      Label to = m;  // an m piece takes the label of a cell next to it
      for (size_t i = 0; i < star.size() && to == m && mesh.labels[star[cheapest]] == m; ++i)
        if (find_root(piece, uint32_t(i)) == cheapest)
          for (int f = 0; f < 4; ++f) {
            const int32_t d = mesh.neighbors[star[i]][f];
            if (mesh.cells[star[i]][f] != v && mesh.labels[d] != m) to = mesh.labels[d];
          }
      for (size_t i = 0; i < star.size(); ++i)
        if (find_root(piece, uint32_t(i)) == cheapest) {
          mesh.labels[star[i]] = to;
          touched[star[i]] = 1;
          ++round_changed;
        }
    }
    changed += round_changed;
    if (!round_changed) break;
  }
  return changed;
}

size_t repair_surface(const std::vector<Vec3>& positions, TetMesh& mesh) {
  size_t changed = repair_nonmanifold_edges(positions, mesh);
  if (const size_t pinches = repair_pinched_vertices(positions, mesh))
    changed += pinches + repair_nonmanifold_edges(positions, mesh);
  return changed;
}

std::map<Label, MaterialStats> material_stats(const std::vector<Vec3>& positions,
                                              const TetMesh& mesh,
                                              const std::vector<MaterialSurface>& surfaces) {
  std::map<Label, MaterialStats> stats;
  for (size_t c = 0; c < mesh.size(); ++c) {
    if (mesh.labels[c] == kAir) continue;
    const auto& v = mesh.cells[c];
    stats[mesh.labels[c]].volume +=
        signed_volume({positions[v[0]], positions[v[1]], positions[v[2]], positions[v[3]]});
  }
  for (const MaterialSurface& s : surfaces) {
    MaterialStats& st = stats[s.material];
    st.faces = int64_t(s.faces.size());
    st.vertices = int64_t(s.vertices.size());
    // Edges as (low vertex, high vertex, face), sorted so that a run shares one edge.
    std::vector<std::array<uint32_t, 3>> edges;
    edges.reserve(3 * s.faces.size());
    for (uint32_t f = 0; f < s.faces.size(); ++f) {
      const auto& t = s.faces[f];
      const Vec3 a = positions[s.vertices[t[0]]], b = positions[s.vertices[t[1]]],
                 c = positions[s.vertices[t[2]]];
      st.area += 0.5 * norm(cross(b - a, c - a));
      for (int k = 0; k < 3; ++k)
        edges.push_back({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]), f});
    }
    std::sort(edges.begin(), edges.end());
    std::vector<uint32_t> parent(s.faces.size());
    std::iota(parent.begin(), parent.end(), 0u);
    int64_t unique_edges = 0;
    bool closed = true;
    for (size_t i = 0; i < edges.size();) {
      size_t j = i;
      while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) {
        parent[find_root(parent, edges[j][2])] = find_root(parent, edges[i][2]);
        ++j;
      }
      if (j - i != 2 && closed) {
        closed = false;  // the first edge not shared by exactly two faces: where to look
        st.defect = 0.5 * (positions[s.vertices[edges[i][0]]] + positions[s.vertices[edges[i][1]]]);
        st.defect_faces = int64_t(j - i);
      }
      ++unique_edges;
      i = j;
    }
    st.closed = closed && !s.faces.empty();
    std::vector<Link> links;  // key: the surface's vertex
    links.reserve(3 * s.faces.size());
    for (const auto& t : s.faces)
      for (int k = 0; k < 3; ++k)
        links.push_back({uint64_t(t[k]) << 32, t[(k + 1) % 3], t[(k + 2) % 3]});
    st.pinched_vertices = int64_t(pinched_keys(links, s.vertices.size()).size());
    st.euler_characteristic = st.vertices - unique_edges + st.faces;
    for (uint32_t f = 0; f < parent.size(); ++f) st.components += find_root(parent, f) == f;
  }
  return stats;
}

VertexCurvature vertex_curvature(const std::vector<Vec3>& positions,
                                 const MaterialSurface& surface) {
  const size_t n = surface.vertices.size();
  VertexCurvature out;
  out.normal.assign(n, Vec3{});
  out.mean.assign(n, 0.0);
  out.area.assign(n, 0.0);
  std::vector<Vec3> laplacian(n, Vec3{});  // sum_j (cot a + cot b)(x_i - x_j)
  for (const auto& f : surface.faces) {
    const Vec3 x[3] = {positions[surface.vertices[f[0]]], positions[surface.vertices[f[1]]],
                       positions[surface.vertices[f[2]]]};
    const Vec3 twice_area_normal = cross(x[1] - x[0], x[2] - x[0]);
    const double area = 0.5 * norm(twice_area_normal);
    if (!(area > 0)) continue;  // a degenerate face adds nothing
    double cot[3];              // cotangent of the angle at each corner
    bool obtuse[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = x[(k + 1) % 3] - x[k], b = x[(k + 2) % 3] - x[k];
      cot[k] = dot(a, b) / (2 * area);
      obtuse[k] = dot(a, b) < 0;
    }
    const bool any_obtuse = obtuse[0] || obtuse[1] || obtuse[2];
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;  // the edge opposite corner k
      const Vec3 e = x[i] - x[j];
      laplacian[f[i]] += cot[k] * e;
      laplacian[f[j]] -= cot[k] * e;
      out.normal[f[k]] += twice_area_normal;
      // Mixed area: the Voronoi part of the face for a non-obtuse face, else area/2 at the
      // obtuse corner and area/4 at the others.
      if (!any_obtuse) {
        const Vec3 to_i = x[i] - x[k], to_j = x[j] - x[k];
        out.area[f[k]] += (dot(to_i, to_i) * cot[j] + dot(to_j, to_j) * cot[i]) / 8;
      } else {
        out.area[f[k]] += obtuse[k] ? area / 2 : area / 4;
      }
    }
  }
  for (size_t v = 0; v < n; ++v) {
    const double len = norm(out.normal[v]);
    if (len > 0) out.normal[v] = (1 / len) * out.normal[v];
    if (out.area[v] > 0) out.mean[v] = dot(laplacian[v], out.normal[v]) / (4 * out.area[v]);
  }
  return out;
}

}  // namespace ddmesh
