#pragma once
// Packing text format shared with the peer codes: header "# Lx Ly Lz N", then "x y z r" (SI).
#include <filesystem>
#include <vector>

#include "core/Vec3.h"

namespace dembreak {

struct PackingFile {
  Vec3 length{};
  std::vector<Vec3> position;
  std::vector<double> radius;
};

PackingFile read_packing(const std::filesystem::path& path);

}  // namespace dembreak
