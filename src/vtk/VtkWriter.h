#pragma once
// ParaView-readable VTK XML files, ASCII: PolyData pieces (.vtp) of points with vertices, lines
// and polygons and their point and cell arrays, and the collection file (.pvd) of a time series.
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

/// Cells are lists of point indices. VTK orders a piece's cells verts, lines, polys; cell arrays
/// follow that order.
struct PolyData {
  std::vector<Vec3> points;
  std::vector<std::vector<std::uint64_t>> verts, lines, polys;
  std::vector<DataArray> point_data, cell_data;
  std::size_t cell_count() const { return verts.size() + lines.size() + polys.size(); }
};

/// The .vtp text. Throws std::logic_error if an array's size does not match its points or cells.
std::string polydata_xml(const PolyData& data);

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
