#include "neighbor/NeighborGrid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/Error.h"

namespace dembreak {

namespace {

struct Grid {
  std::array<int, 3> n{1, 1, 1};
  Vec3 origin{}, inv_h{};
  std::array<bool, 3> periodic{false, false, false};

  int coord(double x, int k) const {
    int c = static_cast<int>(std::floor((x - origin[k]) * inv_h[k]));
    if (periodic[k]) {
      c %= n[k];
      if (c < 0) c += n[k];
    } else {
      c = std::clamp(c, 0, n[k] - 1);
    }
    return c;
  }
  std::size_t index(int cx, int cy, int cz) const { return (static_cast<std::size_t>(cz) * n[1] + cy) * n[0] + cx; }
  std::size_t total() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
};

Grid make_grid(std::span<const Vec3> position, const Domain& domain, double h) {
  Grid g;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  for (const Vec3& p : position)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  // Cap the number of cells so that a stray particle cannot exhaust memory.
  constexpr double max_cells_per_axis = 1024.0;
  for (int k = 0; k < 3; ++k) {
    g.periodic[k] = domain.periodic[k];
    if (domain.periodic[k]) {
      const double len = domain.hi[k] - domain.lo[k];
      const int n = static_cast<int>(std::floor(len / h));
      if (n < 3)
        throw InputError("periodic cell length " + std::to_string(len) + " m on axis " + std::string(1, "xyz"[k]) +
                         " is shorter than 3 × (2 R_max + skin) = " + std::to_string(3 * h) +
                         " m; enlarge the cell or reduce the skin");
      g.n[k] = std::min(n, static_cast<int>(max_cells_per_axis));
      g.origin[k] = domain.lo[k];
      g.inv_h[k] = g.n[k] / len;
    } else {
      const double len = std::max(hi[k] - lo[k], h);
      const double hk = std::max(h, len / max_cells_per_axis);
      g.n[k] = std::max(1, static_cast<int>(std::ceil(len / hk)));
      g.origin[k] = lo[k];
      g.inv_h[k] = 1.0 / hk;
    }
  }
  return g;
}

}  // namespace

std::vector<SlotPair> find_candidate_pairs(std::span<const Vec3> position, std::span<const double> radius,
                                           const Domain& domain, double skin) {
  const std::size_t np = position.size();
  if (np < 2) return {};
  const double rmax = *std::max_element(radius.begin(), radius.end());
  const Grid g = make_grid(position, domain, 2.0 * rmax + skin);

  // Counting sort of slots by cell.
  std::vector<std::uint32_t> cell_of(np);
  std::vector<std::uint32_t> cell_start(g.total() + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < np; ++i) {
    const Vec3& p = position[i];
    cell_of[i] = static_cast<std::uint32_t>(g.index(g.coord(p.x, 0), g.coord(p.y, 1), g.coord(p.z, 2)));
  }
  for (std::size_t i = 0; i < np; ++i) ++cell_start[cell_of[i] + 1];
  for (std::size_t c = 0; c < g.total(); ++c) cell_start[c + 1] += cell_start[c];
  std::vector<std::uint32_t> sorted(np);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < np; ++i) sorted[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Visits the candidates j > i of slot i; `emit` is called in a fixed order.
  auto visit = [&](std::size_t i, auto&& emit) {
    const Vec3& pi = position[i];
    const double ri = radius[i];
    const std::size_t ci = cell_of[i];
    const int cx = static_cast<int>(ci % g.n[0]);
    const int cy = static_cast<int>((ci / g.n[0]) % g.n[1]);
    const int cz = static_cast<int>(ci / (static_cast<std::size_t>(g.n[0]) * g.n[1]));
    for (int dz = -1; dz <= 1; ++dz) {
      int z = cz + dz;
      if (g.periodic[2])
        z = (z + g.n[2]) % g.n[2];
      else if (z < 0 || z >= g.n[2])
        continue;
      for (int dy = -1; dy <= 1; ++dy) {
        int y = cy + dy;
        if (g.periodic[1])
          y = (y + g.n[1]) % g.n[1];
        else if (y < 0 || y >= g.n[1])
          continue;
        for (int dx = -1; dx <= 1; ++dx) {
          int x = cx + dx;
          if (g.periodic[0])
            x = (x + g.n[0]) % g.n[0];
          else if (x < 0 || x >= g.n[0])
            continue;
          const std::size_t c = g.index(x, y, z);
          for (std::uint32_t s = cell_start[c]; s < cell_start[c + 1]; ++s) {
            const std::uint32_t j = sorted[s];
            if (j <= i) continue;
            Vec3 d = position[j] - pi;
            domain.minimum_image(d);
            const double cut = ri + radius[j] + skin;
            if (norm2(d) < cut * cut) emit(j);
          }
        }
      }
    }
  };

  // One pass into fixed-size chunks of slots, concatenated in slot order: the list depends on
  // the positions only, never on the thread count or the scheduling.
  constexpr std::size_t chunk = 1024;
  const std::size_t chunks = (np + chunk - 1) / chunk;
  std::vector<std::vector<SlotPair>> part(chunks);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    auto& out = part[c];
    out.reserve(chunk * 6);
    const std::size_t end = std::min(np, (c + 1) * chunk);
    for (std::size_t i = c * chunk; i < end; ++i)
      visit(i, [&](std::uint32_t j) { out.emplace_back(static_cast<std::uint32_t>(i), j); });
  }
  std::vector<std::size_t> start(chunks + 1, 0);
  for (std::size_t c = 0; c < chunks; ++c) start[c + 1] = start[c] + part[c].size();
  std::vector<SlotPair> pairs(start[chunks]);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c)
    std::copy(part[c].begin(), part[c].end(), pairs.begin() + static_cast<std::ptrdiff_t>(start[c]));
  return pairs;
}

std::vector<SlotPair> brute_force_pairs(std::span<const Vec3> position, std::span<const double> radius,
                                        const Domain& domain, double skin) {
  std::vector<SlotPair> pairs;
  for (std::uint32_t i = 0; i < position.size(); ++i)
    for (std::uint32_t j = i + 1; j < position.size(); ++j) {
      Vec3 d = position[j] - position[i];
      domain.minimum_image(d);
      const double cut = radius[i] + radius[j] + skin;
      if (norm2(d) < cut * cut) pairs.emplace_back(i, j);
    }
  return pairs;
}

namespace {
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::vector<std::uint32_t> morton_order(std::span<const Vec3> position, double cell) {
  const std::size_t np = position.size();
  std::vector<std::uint32_t> order(np);
  if (np == 0) return order;
  Vec3 lo = position[0];
  for (const Vec3& p : position)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]);
  std::vector<std::uint64_t> code(np);
  for (std::size_t i = 0; i < np; ++i) {
    std::uint64_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint64_t>(std::min((position[i][k] - lo[k]) / cell, 2097151.0));
    code[i] = spread_bits(c[0]) | spread_bits(c[1]) << 1 | spread_bits(c[2]) << 2;
  }
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return code[x] < code[y]; });
  return order;
}

}  // namespace dembreak
