#include "vtk/VtkWriter.h"

#include <fmt/format.h>
#include <zlib.h>

#include <bit>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace dembreak::vtk {

namespace {

void check_size(const DataArray& a, std::size_t tuples) {
  if (a.values.size() != tuples * static_cast<std::size_t>(a.components))
    throw std::logic_error(fmt::format("vtk array '{}': {} values for {} tuples of {}", a.name, a.values.size(), tuples,
                                       a.components));
}

void check_strings(const StringArray& a) {
  for (const auto& s : a.values)
    if (s.find('\0') != std::string::npos)
      throw std::logic_error(fmt::format("vtk string array '{}': a value holds a NUL", a.name));
}

// ---- ASCII ----

void put_array(std::string& out, const DataArray& a, std::size_t tuples, const char* indent) {
  check_size(a, tuples);
  fmt::format_to(std::back_inserter(out), "{}<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n{}",
                 indent, a.integer ? "Int64" : "Float64", a.name, a.components, indent);
  for (std::size_t k = 0; k < a.values.size(); ++k) {
    if (a.integer)
      fmt::format_to(std::back_inserter(out), "{} ", static_cast<long long>(a.values[k]));
    else
      fmt::format_to(std::back_inserter(out), "{:.9g} ", a.values[k]);
  }
  fmt::format_to(std::back_inserter(out), "\n{}</DataArray>\n", indent);
}

/// VTK's ASCII form of a string array: the bytes of each string as numbers, each string ended by 0.
void put_strings(std::string& out, const StringArray& a) {
  check_strings(a);
  fmt::format_to(std::back_inserter(out),
                 "      <Array type=\"String\" Name=\"{}\" NumberOfTuples=\"{}\" format=\"ascii\">\n        ", a.name,
                 a.values.size());
  for (const auto& s : a.values) {
    for (const char c : s) fmt::format_to(std::back_inserter(out), "{} ", static_cast<unsigned char>(c));
    out += "0 ";
  }
  out += "\n      </Array>\n";
}

void put_cells(std::string& out, const char* tag, const std::vector<std::vector<std::uint64_t>>& cells) {
  if (cells.empty()) return;
  fmt::format_to(std::back_inserter(out), "      <{}>\n        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n        ", tag);
  for (const auto& c : cells)
    for (const auto v : c) fmt::format_to(std::back_inserter(out), "{} ", v);
  out += "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n        ";
  std::uint64_t offset = 0;
  for (const auto& c : cells) fmt::format_to(std::back_inserter(out), "{} ", offset += c.size());
  fmt::format_to(std::back_inserter(out), "\n        </DataArray>\n      </{}>\n", tag);
}

std::string ascii_xml(const PolyData& d) {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n";
  if (!d.field_data.empty()) {
    out += "    <FieldData>\n";
    for (const auto& a : d.field_data) put_strings(out, a);
    out += "    </FieldData>\n";
  }
  fmt::format_to(std::back_inserter(out),
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"{}\">\n",
                 d.points.size(), d.verts.size(), d.lines.size(), d.polys.size());
  out += "      <PointData>\n";
  for (const auto& a : d.point_data) put_array(out, a, d.points.size(), "        ");
  out += "      </PointData>\n      <CellData>\n";
  for (const auto& a : d.cell_data) put_array(out, a, d.cell_count(), "        ");
  out += "      </CellData>\n      <Points>\n        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n        ";
  for (const Vec3& p : d.points) fmt::format_to(std::back_inserter(out), "{:.9g} {:.9g} {:.9g} ", p.x, p.y, p.z);
  out += "\n        </DataArray>\n      </Points>\n";
  put_cells(out, "Verts", d.verts);
  put_cells(out, "Lines", d.lines);
  put_cells(out, "Polys", d.polys);
  out += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

// ---- binary: appended raw data ----

/// `byte_order="LittleEndian"`: every value's bytes lowest first, whatever the host's order.
void put_le(std::string& out, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
}

/// VTK's block size for compressed arrays (vtkXMLWriter::BlockSize).
constexpr std::size_t zlib_block = 32768;

/// The <AppendedData> block: each array's bytes after its header (UInt64). Uncompressed, the
/// header is the byte count. Compressed (vtkZLibDataCompressor), the bytes are cut into blocks of
/// zlib_block, each deflated on its own, and the header is [blocks, zlib_block, size of the last
/// partial block (0 if it is full), the compressed size of each block].
class Appended {
 public:
  explicit Appended(bool compress) : compress_(compress) {}

  /// Appends one array and returns its offset from the start of the block.
  std::uint64_t add(const std::string& raw) {
    const std::uint64_t offset = data_.size();
    if (!compress_) {
      put_le(data_, raw.size());
      data_ += raw;
      return offset;
    }
    const std::size_t blocks = (raw.size() + zlib_block - 1) / zlib_block;
    std::vector<std::string> packed(blocks);
    for (std::size_t k = 0; k < blocks; ++k) {
      const std::size_t begin = k * zlib_block, size = std::min(zlib_block, raw.size() - begin);
      uLongf length = compressBound(size);
      packed[k].resize(length);
      if (compress2(reinterpret_cast<Bytef*>(packed[k].data()), &length,
                    reinterpret_cast<const Bytef*>(raw.data() + begin), size, Z_DEFAULT_COMPRESSION) != Z_OK)
        throw std::runtime_error("zlib could not compress a VTK array");
      packed[k].resize(length);
    }
    put_le(data_, blocks);
    put_le(data_, zlib_block);
    put_le(data_, raw.size() % zlib_block);
    for (const auto& p : packed) put_le(data_, p.size());
    for (const auto& p : packed) data_ += p;
    return offset;
  }
  const std::string& data() const { return data_; }

 private:
  bool compress_;
  std::string data_;
};

std::string bytes_of(const DataArray& a) {
  std::string raw;
  raw.reserve(8 * a.values.size());
  for (const double v : a.values)
    put_le(raw, a.integer ? static_cast<std::uint64_t>(static_cast<std::int64_t>(v)) : std::bit_cast<std::uint64_t>(v));
  return raw;
}

void put_appended_array(std::string& out, Appended& data, const DataArray& a, std::size_t tuples, const char* indent) {
  check_size(a, tuples);
  fmt::format_to(std::back_inserter(out),
                 "{}<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{}\"/>\n",
                 indent, a.integer ? "Int64" : "Float64", a.name, a.components, data.add(bytes_of(a)));
}

void put_appended_cells(std::string& out, Appended& data, const char* tag,
                        const std::vector<std::vector<std::uint64_t>>& cells) {
  if (cells.empty()) return;
  std::string connectivity, offsets;
  std::uint64_t offset = 0;
  for (const auto& c : cells) {
    for (const auto v : c) put_le(connectivity, v);
    put_le(offsets, offset += c.size());
  }
  fmt::format_to(std::back_inserter(out),
                 "      <{}>\n"
                 "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"{}\"/>\n",
                 tag, data.add(connectivity));
  fmt::format_to(std::back_inserter(out),
                 "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"{}\"/>\n      </{}>\n",
                 data.add(offsets), tag);
}

std::string binary_xml(const PolyData& d, bool compress) {
  Appended data(compress);
  std::string out = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\"{}>\n  <PolyData>\n",
      compress ? " compressor=\"vtkZLibDataCompressor\"" : "");
  if (!d.field_data.empty()) {
    out += "    <FieldData>\n";
    for (const auto& a : d.field_data) {
      check_strings(a);
      // Each string followed by a NUL, as vtkXMLWriter writes a vtkStringArray.
      std::string raw;
      for (const auto& s : a.values) raw += s + '\0';
      fmt::format_to(std::back_inserter(out),
                     "      <Array type=\"String\" Name=\"{}\" NumberOfTuples=\"{}\" format=\"appended\" offset=\"{}\"/>\n",
                     a.name, a.values.size(), data.add(raw));
    }
    out += "    </FieldData>\n";
  }
  fmt::format_to(std::back_inserter(out),
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"{}\">\n",
                 d.points.size(), d.verts.size(), d.lines.size(), d.polys.size());
  out += "      <PointData>\n";
  for (const auto& a : d.point_data) put_appended_array(out, data, a, d.points.size(), "        ");
  out += "      </PointData>\n      <CellData>\n";
  for (const auto& a : d.cell_data) put_appended_array(out, data, a, d.cell_count(), "        ");
  out += "      </CellData>\n      <Points>\n";
  DataArray points{"Points", 3, false, {}};
  points.values.reserve(3 * d.points.size());
  for (const Vec3& p : d.points) points.values.insert(points.values.end(), {p.x, p.y, p.z});
  put_appended_array(out, data, points, d.points.size(), "        ");
  out += "      </Points>\n";
  put_appended_cells(out, data, "Verts", d.verts);
  put_appended_cells(out, data, "Lines", d.lines);
  put_appended_cells(out, data, "Polys", d.polys);
  out += "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  out += data.data();
  out += "\n  </AppendedData>\n</VTKFile>\n";
  return out;
}

}  // namespace

std::string polydata_xml(const PolyData& d, const Encoding& encoding) {
  return encoding.binary ? binary_xml(d, encoding.compress) : ascii_xml(d);
}

std::string collection_xml(const std::vector<CollectionEntry>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  // Times are written with 17 digits so that read_collection gives them back exactly.
  for (const auto& e : entries)
    fmt::format_to(std::back_inserter(out), "    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"{}\" file=\"{}\"/>\n",
                   e.time, e.part, e.file);
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

std::vector<CollectionEntry> read_collection(const std::filesystem::path& pvd) {
  std::ifstream in(pvd);
  if (!in) return {};
  std::vector<CollectionEntry> out;
  const std::regex line(R"re(<DataSet timestep="([^"]*)" group="[^"]*" part="([0-9]+)" file="([^"]*)"/>)re");
  std::string text;
  while (std::getline(in, text)) {
    std::smatch m;
    if (!std::regex_search(text, m, line)) continue;
    out.push_back({std::stod(m[1].str()), std::stoi(m[2].str()), m[3].str()});
  }
  return out;
}

}  // namespace dembreak::vtk
