#pragma once
// ParaView-readable VTK XML files: PolyData pieces (.vtp) of points with vertices, lines and
// polygons, their point and cell arrays and a table of names, and the collection file (.pvd) of a
// time series. A piece is binary (VTK's appended raw data, every array optionally compressed with
// zlib as vtkZLibDataCompressor writes it) or ASCII.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/Vec3.h"

namespace dembreak::vtk {

/// A named array with `components` values per point or cell, stored as Float64 or Int64.
struct DataArray {
  std::string name;
  int components = 1;
  bool integer = false;
  std::vector<double> values;  ///< size = components × (points or cells)
};

/// Strings of the whole piece (VTK field data), e.g. the names an index array refers to.
struct StringArray {
  std::string name;
  std::vector<std::string> values;
};

/// Cells are lists of point indices. VTK orders a piece's cells verts, lines, polys; cell arrays
/// follow that order.
struct PolyData {
  std::vector<Vec3> points;
  std::vector<std::vector<std::uint64_t>> verts, lines, polys;
  std::vector<DataArray> point_data, cell_data;
  std::vector<StringArray> field_data;
  std::size_t cell_count() const { return verts.size() + lines.size() + polys.size(); }
};

/// How a piece is encoded. Binary arrays are exact (Float64 as stored); ASCII prints 9
/// significant digits. `compress` applies to binary only.
struct Encoding {
  bool binary = true;
  bool compress = true;
};

/// The .vtp file. Throws std::logic_error if an array's size does not match its points or cells,
/// or a string holds a NUL (it ends the string in the file).
std::string polydata_xml(const PolyData& data, const Encoding& encoding = {});

/// One entry of a .pvd collection.
struct CollectionEntry {
  double time = 0.0;
  int part = 0;
  std::string file;  ///< relative to the .pvd's folder
};
std::string collection_xml(const std::vector<CollectionEntry>& entries);
/// The entries of a .pvd written by collection_xml (empty if the file does not exist).
std::vector<CollectionEntry> read_collection(const std::filesystem::path& pvd);

}  // namespace dembreak::vtk
