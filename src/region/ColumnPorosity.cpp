#include "region/ColumnPorosity.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/Parallel.h"
#include "region/Region.h"

namespace dembreak {

namespace {

/// One column at a time, each visiting the particles of the 2-D cells around it: serves the
/// periodic case, where the nearest image of a particle depends on the column.
std::vector<double> column_porosity_by_cells(const ParticleStore& p, const Domain& domain, double column_height,
                                             std::span<const std::uint32_t> slots, double column_radius,
                                             double spacing) {
  std::vector<double> porosity(slots.size(), 0.0);
  if (slots.empty()) return porosity;
  const std::size_t n = p.size();
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  // A particle reaches into a column when its centre lies within R_loc + R of the column axis:
  // a 2-D cell list in x-y with cells at least R_loc + R_max wide finds them in the 3 × 3 cells
  // around the column's cell.
  const double reach = column_radius + rmax;
  struct Axis {
    double lo = 0.0, width = 1.0;
    long cells = 1;
    bool periodic = false;
    long cell(double x) const {
      const long c = static_cast<long>(std::floor((x - lo) / width));
      if (periodic) return ((c % cells) + cells) % cells;
      return std::clamp(c, 0L, cells - 1);
    }
  };
  Axis axes[2];
  for (int k = 0; k < 2; ++k) {
    Axis& a = axes[k];
    a.periodic = domain.periodic[k];
    double lo = domain.lo[k], hi = domain.hi[k];
    if (!a.periodic) {
      // Walls need not sit on the domain faces: bin over the particles' own extent.
      lo = hi = p.position[0][k];
      for (const Vec3& x : p.position) {
        lo = std::min(lo, x[k]);
        hi = std::max(hi, x[k]);
      }
    }
    a.lo = lo;
    a.cells = std::max(1L, static_cast<long>(std::floor((hi - lo) / reach)));
    a.width = hi > lo ? (hi - lo) / static_cast<double>(a.cells) : 1.0;
  }
  const std::size_t cells = static_cast<std::size_t>(axes[0].cells * axes[1].cells);
  std::vector<std::uint32_t> offset(cells + 1, 0), members(n);
  std::vector<std::uint32_t> cell_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of[i] = static_cast<std::uint32_t>(axes[0].cell(p.position[i].x) * axes[1].cells + axes[1].cell(p.position[i].y));
    ++offset[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) offset[c + 1] += offset[c];
  {
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i) members[fill[cell_of[i]]++] = i;
  }
  // Neighbour cells of cell c along one axis: c − 1 … c + 1, wrapped or clipped; every cell when
  // there are fewer than three (no cell visited twice).
  auto neighbours = [](const Axis& a, long c, long out[3]) {
    if (a.cells < 3) {
      for (long k = 0; k < a.cells; ++k) out[k] = k;
      return static_cast<int>(a.cells);
    }
    int m = 0;
    for (long d = -1; d <= 1; ++d) {
      long q = c + d;
      if (a.periodic)
        q = (q + a.cells) % a.cells;
      else if (q < 0 || q >= a.cells)
        continue;
      out[m++] = q;
    }
    return m;
  };
  // Column volume = area × current platen separation (docs/model.md §7.3).
  const double volume = std::numbers::pi * column_radius * column_radius * column_height;
  // Lattice points of a particle lie within its radius of its centre (its centre's cell point,
  // for one too small to cover a point, within δ): with this margin a particle wholly inside or
  // outside the column is decided without visiting its points, to the same value bit for bit.
  const double safety = 1e-9 * column_radius;
  const std::size_t count = slots.size();
#pragma omp parallel for schedule(dynamic, 4) if (count > 1)  // a column costs ~1 ms
  for (std::size_t t = 0; t < count; ++t) {
    const Vec3 centre = p.position[slots[t]];
    const Region column = DiscColumn{centre.x, centre.y, column_radius};
    long nx[3], ny[3];
    const int mx = neighbours(axes[0], axes[0].cell(centre.x), nx);
    const int my = neighbours(axes[1], axes[1].cell(centre.y), ny);
    double solid = 0.0;
    for (int ix = 0; ix < mx; ++ix)
      for (int iy = 0; iy < my; ++iy) {
        const std::size_t c = static_cast<std::size_t>(nx[ix] * axes[1].cells + ny[iy]);
        for (std::uint32_t e = offset[c]; e < offset[c + 1]; ++e) {
          const std::uint32_t q = members[e];
          // The periodic image nearest the column, as measure_region takes it.
          Vec3 d = p.position[q] - centre;
          domain.minimum_image(d);
          const double rq = p.radius[q], margin = std::max(rq, spacing), s = std::hypot(d.x, d.y);
          if (s >= column_radius + margin + safety) continue;
          if (s + margin < column_radius - safety) {
            solid += 4.0 / 3.0 * std::numbers::pi * rq * rq * rq;  // as column_partial_volume computes it
            continue;
          }
          solid += column_partial_volume(column, centre.x + d.x, centre.y + d.y, rq, spacing);
        }
      }
    porosity[t] = 1.0 - solid / volume;
  }
  return porosity;
}

/// The §7.3 partition deposited once on the global lattice, then each column summed from it:
/// every particle's rescaled chord weights V·w/Σw go to the lattice points of its disc (the
/// point of its centre's cell for one too small to cover a point, as column_partial_volume),
/// and a disc column is the sum over the lattice points inside it. The same terms as
/// column_partial_volume, summed in another order. One pass over the particles' lattice points
/// (~3e2 each) instead of a lattice walk per column over its ~2e2 neighbours, which made the
/// recovery update of ~5e4 crushed grains cost seconds.
std::vector<double> column_porosity_by_lattice(const ParticleStore& p, double column_height,
                                               std::span<const std::uint32_t> slots, double column_radius,
                                               double spacing) {
  const std::size_t n = p.size();
  // Lattice points (i + ½)δ, as column_partial_volume indexes them.
  auto first = [&](double lo) { return static_cast<long>(std::ceil(lo / spacing - 0.5)); };
  auto last = [&](double hi) { return static_cast<long>(std::floor(hi / spacing - 0.5)); };
  auto point = [&](long i) { return (static_cast<double>(i) + 0.5) * spacing; };
  long i_lo = std::numeric_limits<long>::max(), i_hi = std::numeric_limits<long>::min();
  long j_lo = i_lo, j_hi = i_hi;
  for (std::size_t q = 0; q < n; ++q) {
    const Vec3& x = p.position[q];
    const double r = std::max(p.radius[q], spacing);
    i_lo = std::min(i_lo, first(x.x - r) - 1);
    i_hi = std::max(i_hi, last(x.x + r) + 1);
    j_lo = std::min(j_lo, first(x.y - r) - 1);
    j_hi = std::max(j_hi, last(x.y + r) + 1);
  }
  const std::size_t nx = static_cast<std::size_t>(i_hi - i_lo + 1), ny = static_cast<std::size_t>(j_hi - j_lo + 1);
  // Row j holds nx + 1 prefix sums of the solid volume deposited on its points.
  std::vector<double> row_sum(ny * (nx + 1), 0.0);
  auto cell = [&](long i, long j) -> double& {
    return row_sum[static_cast<std::size_t>(j - j_lo) * (nx + 1) + static_cast<std::size_t>(i - i_lo) + 1];
  };
  // Each thread owns a band of rows and deposits, in particle order, only onto its rows: every
  // lattice point receives the same terms in the same order as in one pass over the particles,
  // whatever the thread count. A particle straddling two bands is weighed in both.
  const int bands = omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(bands) if (n > parallel_min_items)
  for (int band = 0; band < bands; ++band) {
    const long band_lo = j_lo + static_cast<long>(ny) * band / bands;
    const long band_hi = j_lo + static_cast<long>(ny) * (band + 1) / bands;  // exclusive
    std::vector<double> chord;  // the particle's weights 2 sqrt(R² − s²), −1 outside its disc
    for (std::size_t q = 0; q < n; ++q) {
      const double x = p.position[q].x, y = p.position[q].y, r = p.radius[q];
      const long a0 = first(x - r), a1 = last(x + r), b0 = first(y - r), b1 = last(y + r);
      const long home = static_cast<long>(std::floor(y / spacing));
      if (std::max(b1, home) < band_lo || std::min(b0, home) >= band_hi) continue;
      const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
      const long rows = std::max(b1 - b0 + 1, 0L);
      chord.resize(static_cast<std::size_t>(std::max(a1 - a0 + 1, 0L) * rows));
      double total = 0.0;
      for (long i = a0; i <= a1; ++i)
        for (long j = b0; j <= b1; ++j) {
          const double s2 = (point(i) - x) * (point(i) - x) + (point(j) - y) * (point(j) - y);
          double& w = chord[static_cast<std::size_t>((i - a0) * rows + (j - b0))];
          w = -1.0;
          if (s2 < r * r) {
            w = 2.0 * std::sqrt(r * r - s2);
            total += w;
          }
        }
      if (total == 0.0) {
        if (home >= band_lo && home < band_hi) cell(static_cast<long>(std::floor(x / spacing)), home) += volume;
        continue;
      }
      for (long i = a0; i <= a1; ++i)
        for (long j = std::max(b0, band_lo); j <= std::min(b1, band_hi - 1); ++j) {
          const double w = chord[static_cast<std::size_t>((i - a0) * rows + (j - b0))];
          if (w >= 0.0) cell(i, j) += volume * (w / total);
        }
    }
  }
#pragma omp parallel for schedule(static) if (n > parallel_min_items)
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) row_sum[j * (nx + 1) + i + 1] += row_sum[j * (nx + 1) + i];
  auto prefix = [&](long i, long j) {  // Σ of row j's points before i, i clipped to the lattice
    const long k = std::clamp(i, i_lo, i_hi + 1) - i_lo;
    return row_sum[static_cast<std::size_t>(j - j_lo) * (nx + 1) + static_cast<std::size_t>(k)];
  };
  // Column volume = area × current platen separation (docs/model.md §7.3).
  const double volume = std::numbers::pi * column_radius * column_radius * column_height;
  std::vector<double> porosity(slots.size(), 0.0);
  const std::size_t count = slots.size();
#pragma omp parallel for schedule(static) if (count > 64)
  for (std::size_t t = 0; t < count; ++t) {
    const double cx = p.position[slots[t]].x, cy = p.position[slots[t]].y;
    const Region disc = DiscColumn{cx, cy, column_radius};
    auto inside = [&](long i, long j) { return contains(disc, Vec3{point(i), point(j), 0.0}); };
    double solid = 0.0;
    for (long j = std::max(first(cy - column_radius) - 1, j_lo); j <= std::min(last(cy + column_radius) + 1, j_hi); ++j) {
      // The points of a row inside the disc are contiguous: from the chord's ends, widened by
      // one point for rounding, settle each end on the exact predicate the measurement uses.
      const double dy = point(j) - cy;
      const double half = std::sqrt(std::max(column_radius * column_radius - dy * dy, 0.0));
      long lo = first(cx - half) - 1, hi = last(cx + half) + 1;
      while (lo <= hi && !inside(lo, j)) ++lo;
      while (hi >= lo && !inside(hi, j)) --hi;
      if (hi >= lo) solid += prefix(hi + 1, j) - prefix(lo, j);
    }
    porosity[t] = 1.0 - solid / volume;
  }
  return porosity;
}

}  // namespace

std::vector<double> local_column_porosity(const ParticleStore& particles, const Domain& domain, double column_height,
                                          std::span<const std::uint32_t> slots, double column_radius, double spacing,
                                          ColumnSum method) {
  if (slots.empty()) return std::vector<double>(0);
  // The deposit costs ~3e2 lattice points per particle, a column walk ~1 ms: the walk is cheaper
  // for a few columns, e.g. the grains that crush in one cycle, whose φ_c this records. The
  // choice depends on the counts only, so a run stays deterministic.
  const bool few_columns = slots.size() * 1000 < particles.size();
  const bool walk = method == ColumnSum::per_column || (method == ColumnSum::automatic && few_columns);
  if (walk || domain.periodic[0] || domain.periodic[1])
    return column_porosity_by_cells(particles, domain, column_height, slots, column_radius, spacing);
  return column_porosity_by_lattice(particles, column_height, slots, column_radius, spacing);
}


}  // namespace dembreak
