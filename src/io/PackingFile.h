#pragma once
// Packing text format shared with the peer codes: header "# Lx Ly Lz N", then "x y z r" (SI).
#include <cstddef>
#include <filesystem>
#include <utility>
#include <vector>

#include "core/Vec3.h"

namespace dembreak {

struct PackingFile {
  Vec3 length{};
  std::vector<Vec3> position;
  std::vector<double> radius;
};

PackingFile read_packing(const std::filesystem::path& path);

/// Writes the packing in the text format above, 17 significant digits (each value reads back
/// exactly), atomically.
void write_packing(const std::filesystem::path& path, const PackingFile& packing);

/// Writes the packing as a LAMMPS data file for `atom_style sphere` (LIGGGHTS: `granular`), whose
/// Atoms lines are "id type diameter density x y z": one atom type, the periodic box [0, L], the
/// same 17-digit values as the text format, atomically.
void write_lammps_data(const std::filesystem::path& path, const PackingFile& packing, double density);

/// Writes index pairs (0-based, "i j" per line), atomically: the overlapping pairs, which the
/// peers' bonded runs bond.
void write_index_pairs(const std::filesystem::path& path, const std::vector<std::pair<std::size_t, std::size_t>>& pairs);

}  // namespace dembreak
