#include "ddmesh/io/mesh_file.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

namespace ddmesh {

namespace {

// The lines of an OFF file that hold tokens, split into them, comments (from a #) dropped.
class OffLines {
 public:
  explicit OffLines(std::istream& in) : in_(in) {}
  bool next(std::vector<std::string>& tokens) {  // the next line with tokens
    while (std::getline(in_, line_)) {
      ++number_;
      line_ = line_.substr(0, line_.find('#'));
      std::istringstream words(line_);
      tokens.clear();
      for (std::string w; words >> w;) tokens.push_back(w);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  std::string at() const { return "line " + std::to_string(number_); }

 private:
  std::istream& in_;
  std::string line_;
  long number_ = 0;
};

// Whether w is a non-negative decimal integer of at most 12 digits, then its value in out.
bool is_count(const std::string& w, long& out) {
  if (w.empty() || w.size() > 12 || w.find_first_not_of("0123456789") != std::string::npos)
    return false;
  out = std::stol(w);
  return true;
}

// The first line of `in` on which a # does not start the line, or "".
std::string misplaced_comment(std::istream& in) {
  std::string line;
  for (long number = 1; std::getline(in, line); ++number) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos && hash != line.find_first_not_of(" \t\r\v\f"))
      return "line " + std::to_string(number) +
             ": a # that does not start its line (ddmesh reads comments only on lines of their "
             "own)";
  }
  return "";
}

// What is wrong with the OFF header (up to the counts V F E, read into nv and nf), or "".
std::string diagnose_off_header(OffLines& lines, std::uintmax_t bytes, bool size_known, long& nv,
                                long& nf) {
  std::vector<std::string> t;
  if (!lines.next(t)) return "the file is empty";
  if (t[0] != "OFF")
    return "no OFF header (ddmesh reads ASCII OFF; COFF, NOFF, 4OFF and binary OFF are not read)";
  t.erase(t.begin());
  if (t.empty() && !lines.next(t)) return "truncated in the header";
  long ne = -1;
  if (t.size() < 3 || !is_count(t[0], nv) || !is_count(t[1], nf) || !is_count(t[2], ne))
    return lines.at() + ": the header's counts are not three non-negative integers";
  // CGAL doubles the edge count (which it does not use) in an int.
  if (ne > 1073741823)
    return lines.at() + ": the header's edge count " + std::to_string(ne) +
           " is more than ddmesh reads (at most 1073741823; the count is not used)";
  // Each vertex takes at least 6 bytes ("0 0 0\n"), each face 8 ("3 0 1 2\n").
  if (!size_known || double(nv) * 6 + double(nf) * 8 > double(bytes))
    return "the header claims " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
           " faces, more than the file's " + std::to_string(bytes) + " bytes can hold";
  return "";
}

// What is wrong with the nv vertex lines and the nf face lines after the header, or "".
std::string diagnose_off_body(OffLines& lines, long nv, long nf) {
  std::vector<std::string> t;
  for (long v = 0; v < nv; ++v) {
    if (!lines.next(t))
      return "truncated: the file ends in vertex " + std::to_string(v) + " of " +
             std::to_string(nv);
    if (t.size() < 3)
      return lines.at() + ": vertex " + std::to_string(v) + " has fewer than 3 coordinates";
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      const double x = std::strtod(t[k].c_str(), &end);
      if (*end != 0 || !std::isfinite(x))
        return "vertex " + std::to_string(v) + " has a non-finite or unreadable coordinate '" +
               t[k] + "'";
    }
  }
  for (long f = 0; f < nf; ++f) {
    if (!lines.next(t))
      return "truncated: the file ends before face " + std::to_string(f) + " of " +
             std::to_string(nf);
    long n = 0;
    if (!is_count(t[0], n) || n < 3 || n > 1000 || long(t.size()) < n + 1)
      return lines.at() + ": face " + std::to_string(f) +
             " does not start with a vertex count of 3 to 1000 followed by as many indices";
    for (long k = 1; k <= n; ++k) {
      long i = -1;
      if (!is_count(t[k], i) || i >= nv)
        return "face " + std::to_string(f) + " refers to vertex " + t[k] +
               ", which does not exist (" + std::to_string(nv) + " vertices)";
    }
  }
  return "";
}

// What is wrong with an OFF file, or "" when nothing is: ddmesh reads ASCII OFF ("OFF" header,
// then V F E, V lines of x y z, F lines of n i_1 .. i_n; anything after those on a line, such
// as colors, is ignored; comments are lines that start with #, as CGAL reads a # elsewhere
// as data). Checked before CGAL reads the file: CGAL 5.5's OFF
// reader converts face indices such as -1 or 1e30 to unsigned integers and multiplies the
// header's counts, the unused edge count too, in int (undefined behavior, found by
// fuzz/fuzz_mesh.cpp), and reserves
// memory for whatever counts the header claims.
std::string diagnose_off(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (std::string why = misplaced_comment(in); !why.empty()) return why;
  in.clear();
  in.seekg(0);
  OffLines lines(in);
  long nv = -1, nf = -1;
  if (std::string why = diagnose_off_header(lines, bytes, !ec, nv, nf); !why.empty()) return why;
  return diagnose_off_body(lines, nv, nf);
}

bool is_ply_real(const std::string& t) {
  return t == "float" || t == "float32" || t == "double" || t == "float64";
}
bool is_ply_int(const std::string& t) {
  return t == "int" || t == "int32" || t == "uint" || t == "uint32";
}
bool is_ply_scalar(const std::string& t) {
  return is_ply_real(t) || is_ply_int(t) || t == "char" || t == "int8" || t == "uchar" ||
         t == "uint8" || t == "short" || t == "int16" || t == "ushort" || t == "uint16";
}

// What a PLY header has declared so far.
struct PlyLayout {
  std::string element;  // the current element, "" before the first
  bool has_x = false, has_y = false, has_z = false, has_faces = false;
};

// What is wrong with the rest of a `property` line (`words` after the keyword) of the current
// element, or "", noting in `layout` the properties ddmesh needs.
std::string diagnose_ply_property(std::istringstream& words, PlyLayout& layout) {
  const std::string& element = layout.element;
  if (element.empty()) return "a property before any element";
  std::string type, name;
  words >> type;
  if (type == "list") {
    std::string count, index;
    words >> count >> index >> name;
    if (element != "face" || (name != "vertex_indices" && name != "vertex_index") ||
        !(count == "uchar" || count == "uint8" || is_ply_int(count)) || !is_ply_int(index))
      return "list property '" + name + "' (ddmesh reads a face's vertex_indices, " +
             "counted by uchar or int, of int or uint)";
    layout.has_faces = true;
    return "";
  }
  words >> name;
  if (!is_ply_scalar(type)) return "property '" + name + "' of unknown type '" + type + "'";
  const bool coordinate = name == "x" || name == "y" || name == "z";
  const bool normal = name == "nx" || name == "ny" || name == "nz";
  const bool color = name == "red" || name == "green" || name == "blue" || name == "alpha";
  if (element == "vertex" && (coordinate || normal) && !is_ply_real(type))
    return "vertex property '" + name + "' must be float or double, not " + type;
  if (color && type != "uchar" && type != "uint8")
    return "color property '" + name + "' must be uchar, not " + type;
  if (element == "vertex") {
    layout.has_x = layout.has_x || name == "x";
    layout.has_y = layout.has_y || name == "y";
    layout.has_z = layout.has_z || name == "z";
  }
  return "";
}

// What is wrong with a PLY file's header for CGAL 5.5's reader, or "" when nothing is. That
// reader trusts the header: a property before any element, or x, y, z declared as integers,
// make it write through an empty vector or call through a null pointer (both found by
// fuzz/fuzz_mesh.cpp). So only the layouts it reads safely pass: a `vertex` element with
// float or double x, y, z (and optional normals, uchar colors), a `face` element with a list
// of int or uint `vertex_indices` (or `vertex_index`) counted by a uchar or an int, and, on
// either, other scalar properties (which it skips).
std::string diagnose_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  std::string line;
  bool format = false;
  PlyLayout layout;
  for (int number = 1; std::getline(in, line) && number < 100000; ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    const std::string at = "PLY header line " + std::to_string(number) + ": ";
    if (number == 1) {
      if (keyword != "ply" || words >> keyword) return at + "the file does not start with 'ply'";
      continue;
    }
    if (keyword == "format") {
      std::string kind, version;
      words >> kind >> version;
      if ((kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian") ||
          version != "1.0")
        return at + "unknown format '" + kind + " " + version + "'";
      format = true;
      continue;
    }
    if (keyword != "comment" && keyword != "obj_info" && !format)
      return at + "'" + keyword + "' before the format line";
    if (keyword == "end_header") {
      if (!(layout.has_x && layout.has_y && layout.has_z))
        return at + "no float x, y and z on the vertices";
      if (!layout.has_faces) return at + "no face element with a vertex_indices list";
      return "";
    }
    if (keyword == "element") {
      std::string n;
      words >> layout.element >> n;
      const std::string& element = layout.element;
      if (element != "vertex" && element != "face")
        return at + "element '" + element + "' (ddmesh reads vertex and face)";
      // Every record takes at least a byte: a larger count is a lie CGAL would allocate for.
      if (n.empty() || n.size() > 18 || n.find_first_not_of("0123456789") != std::string::npos ||
          ec || std::stoull(n) > bytes)
        return at + "element " + element + " has the count '" + n +
               "', not an integer the file's " + std::to_string(bytes) + " bytes can hold";
    } else if (keyword == "property") {
      if (std::string why = diagnose_ply_property(words, layout); !why.empty()) return at + why;
    }
  }
  return "";  // no header end: CGAL refuses the file itself
}

// What is wrong with the file before CGAL reads it, or "": the format checks above by extension.
std::string diagnose_format(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension == ".ply" || extension == ".PLY") return diagnose_ply_header(path);
  if (extension == ".off" || extension == ".OFF") return diagnose_off(path);
  return "";
}

// What is wrong with a soup that CGAL read, or "".
std::string diagnose_soup(const PolygonSoup& soup) {
  const auto& [points, polygons] = soup;
  if (points.empty() || polygons.empty()) return "the mesh is empty";
  for (size_t v = 0; v < points.size(); ++v)
    if (!is_finite(points[v]))
      return "vertex " + std::to_string(v) + " has a non-finite coordinate";
  for (size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() < 3) return "face " + std::to_string(f) + " has fewer than 3 vertices";
    for (size_t v : polygons[f])
      if (v >= points.size())
        return "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
               ", which does not exist (" + std::to_string(points.size()) + " vertices)";
  }
  return "";
}

}  // namespace

std::string read_polygon_soup(const std::string& path, PolygonSoup& soup) {
  soup = {};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return "no such mesh file";
  if (std::string why = diagnose_format(path); !why.empty()) return why;
  std::vector<CGAL::Epick::Point_3> points;
  bool read = false;
  try {
    read = CGAL::IO::read_polygon_soup(path, points, soup.polygons);
  } catch (const std::exception& e) {
    return std::string("cannot be read: ") + e.what();
  }
  if (!read)
    return "cannot be read as OFF, OBJ, STL or PLY (unknown extension, or a malformed or "
           "truncated file)";
  soup.points.clear();
  for (const auto& p : points) soup.points.push_back({p.x(), p.y(), p.z()});
  return diagnose_soup(soup);
}

size_t merge_coincident_points(PolygonSoup& soup) {
  std::map<std::tuple<double, double, double>, size_t> first;
  std::vector<size_t> to(soup.points.size());
  size_t merged = 0;
  for (size_t v = 0; v < soup.points.size(); ++v) {
    const Vec3 p = soup.points[v];
    const auto [it, inserted] = first.emplace(std::tuple{p.x, p.y, p.z}, v);
    to[v] = it->second;
    merged += !inserted;
  }
  std::vector<std::vector<size_t>> polygons;
  for (const auto& polygon : soup.polygons) {
    std::vector<size_t> q;
    for (size_t v : polygon)
      if (q.empty() || q.back() != to[v]) q.push_back(to[v]);
    while (q.size() > 1 && q.back() == q.front()) q.pop_back();
    if (q.size() >= 3) polygons.push_back(std::move(q));
  }
  soup.polygons = std::move(polygons);
  return merged;
}

}  // namespace ddmesh
