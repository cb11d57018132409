#include "io/PackingFile.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "core/Error.h"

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

}  // namespace dembreak
