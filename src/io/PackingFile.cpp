#include "io/PackingFile.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "core/Error.h"
#include "io/AtomicFile.h"

namespace dembreak {

PackingFile read_packing(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("--packing {}: cannot open the file", path.string()));
  PackingFile p;
  std::string line;
  std::size_t n = 0;
  if (!std::getline(in, line) || line.empty() || line[0] != '#')
    throw InputError(fmt::format("{}:1: expected the header '# Lx Ly Lz N'", path.string()));
  {
    std::istringstream hs(line.substr(1));
    if (!(hs >> p.length.x >> p.length.y >> p.length.z >> n) || p.length.x <= 0 || p.length.y <= 0 || p.length.z <= 0)
      throw InputError(fmt::format("{}:1: expected the header '# Lx Ly Lz N' with positive lengths", path.string()));
  }
  p.position.reserve(n);
  p.radius.reserve(n);
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    Vec3 x;
    double r;
    if (!(ls >> x.x >> x.y >> x.z >> r))
      throw InputError(fmt::format("{}:{}: expected 'x y z r'", path.string(), lineno));
    if (!(r > 0.0)) throw InputError(fmt::format("{}:{}: radius {} must be positive", path.string(), lineno, r));
    p.position.push_back(x);
    p.radius.push_back(r);
  }
  if (p.position.size() != n)
    throw InputError(fmt::format("{}: header says {} particles, file has {}", path.string(), n, p.position.size()));
  return p;
}

void write_packing(const std::filesystem::path& path, const PackingFile& packing) {
  std::string out = fmt::format("# {:.17g} {:.17g} {:.17g} {}\n", packing.length.x, packing.length.y, packing.length.z,
                                packing.position.size());
  for (std::size_t i = 0; i < packing.position.size(); ++i) {
    const Vec3& x = packing.position[i];
    out += fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}\n", x.x, x.y, x.z, packing.radius[i]);
  }
  write_file_atomically(path, out);
}

void write_lammps_data(const std::filesystem::path& path, const PackingFile& packing, double density) {
  std::string out = fmt::format("LAMMPS data file: dembreak bench --write-packing, {} spheres\n\n{} atoms\n1 atom types\n\n",
                                packing.position.size(), packing.position.size());
  out += fmt::format("0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n0 {:.17g} zlo zhi\n\nAtoms # sphere\n\n", packing.length.x,
                     packing.length.y, packing.length.z);
  for (std::size_t i = 0; i < packing.position.size(); ++i) {
    const Vec3& x = packing.position[i];
    out += fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, 2.0 * packing.radius[i], density, x.x,
                       x.y, x.z);
  }
  write_file_atomically(path, out);
}

void write_index_pairs(const std::filesystem::path& path, const std::vector<std::pair<std::size_t, std::size_t>>& pairs) {
  std::string out;
  for (const auto& [i, j] : pairs) out += fmt::format("{} {}\n", i, j);
  write_file_atomically(path, out);
}

}  // namespace dembreak
