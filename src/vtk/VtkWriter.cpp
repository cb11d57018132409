#include "vtk/VtkWriter.h"

#include <fmt/format.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace dembreak::vtk {

namespace {

void put_array(std::string& out, const DataArray& a, std::size_t tuples, const char* indent) {
  if (a.values.size() != tuples * static_cast<std::size_t>(a.components))
    throw std::logic_error(fmt::format("vtk array '{}': {} values for {} tuples of {}", a.name, a.values.size(), tuples,
                                       a.components));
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

}  // namespace

std::string polydata_xml(const PolyData& d) {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n";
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
