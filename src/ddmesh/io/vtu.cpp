#include "ddmesh/io/vtu.hpp"

#include <bit>
#include <cstring>
#include <sstream>

namespace ddmesh {

namespace {

static_assert(std::endian::native == std::endian::little, "VTU writer assumes little endian");

// The appended data block: each array is a UInt64 byte count followed by its bytes.
class Appended {
 public:
  // Adds an array; returns its offset for the DataArray's `offset` attribute.
  template <typename T>
  size_t add(const std::vector<T>& values) {
    const size_t at = bytes_.size();
    const uint64_t n = values.size() * sizeof(T);
    bytes_.append(reinterpret_cast<const char*>(&n), sizeof n);
    bytes_.append(reinterpret_cast<const char*>(values.data()), n);
    return at;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

std::string array(const char* type, const char* name, int components, size_t offset) {
  std::ostringstream s;
  s << "<DataArray type=\"" << type << "\"";
  if (name[0]) s << " Name=\"" << name << "\"";
  if (components > 1) s << " NumberOfComponents=\"" << components << "\"";
  s << " format=\"appended\" offset=\"" << offset << "\"/>\n";
  return s.str();
}

}  // namespace

std::string encode_vtu(const Frame& frame, const std::vector<Vec3>& previous, double frame_rate) {
  const PointSet& p = frame.points;
  const TetMesh& mesh = frame.mesh;
  Appended data;
  std::vector<double> xyz(3 * p.size()), before(3 * p.size()), velocity(3 * p.size());
  for (size_t v = 0; v < p.size(); ++v)
    for (int i = 0; i < 3; ++i) {
      xyz[3 * v + i] = p.positions[v][i];
      before[3 * v + i] = previous[v][i];
      velocity[3 * v + i] = frame_rate * (p.positions[v][i] - previous[v][i]);
    }
  std::vector<int64_t> connectivity(4 * mesh.size()), offsets(mesh.size());
  for (size_t c = 0; c < mesh.size(); ++c) {
    for (int i = 0; i < 4; ++i) connectivity[4 * c + i] = mesh.cells[c][i];
    offsets[c] = int64_t(4 * (c + 1));
  }
  const std::vector<uint8_t> types(mesh.size(), 10);  // VTK_TETRA
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << p.size() << "\" NumberOfCells=\"" << mesh.size() << "\">\n";
  std::vector<uint8_t> shared(p.size());
  for (size_t v = 0; v < p.size(); ++v) shared[v] = (p.flags[v] & kShared) ? 1 : 0;
  xml << "<PointData Scalars=\"object\">\n"
      << array("UInt64", "id", 1, data.add(p.ids))
      << array("Int32", "object", 1, data.add(p.object))
      << array("UInt8", "shared", 1, data.add(shared))
      << array("Float32", "durability", 1, data.add(p.durability))
      << array("Float64", "previous_position", 3, data.add(before))
      << array("Float64", "velocity", 3, data.add(velocity)) << "</PointData>\n";
  xml << "<CellData Scalars=\"material\">\n"
      << array("Int32", "material", 1, data.add(mesh.labels)) << "</CellData>\n";
  xml << "<Points>\n" << array("Float64", "", 3, data.add(xyz)) << "</Points>\n";
  xml << "<Cells>\n"
      << array("Int64", "connectivity", 1, data.add(connectivity))
      << array("Int64", "offsets", 1, data.add(offsets))
      << array("UInt8", "types", 1, data.add(types)) << "</Cells>\n";
  xml << "</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  std::string out = xml.str();
  out += data.bytes();
  out += "\n</AppendedData>\n</VTKFile>\n";
  return out;
}

std::string encode_pvd(const std::vector<std::pair<int, std::string>>& datasets) {
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& [t, file] : datasets)
    xml << "<DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
  xml << "</Collection>\n</VTKFile>\n";
  return xml.str();
}

}  // namespace ddmesh
