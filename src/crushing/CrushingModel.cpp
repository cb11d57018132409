#include "crushing/CrushingModel.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/Distribution.h"
#include "core/Parallel.h"
#include "core/Random.h"
#include "region/Region.h"

namespace dembreak {

namespace {

/// SplitMix64 finaliser: turns (seed, id) into well-mixed, independent generator seeds.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace

double crushing_strength(const CrushingSettings& s, std::uint64_t id, double radius) {
  Random rng(mix64(s.seed ^ mix64(id)));
  switch (s.distribution) {
    case CrushStrengthDistribution::constant:
      return s.mean_strength;
    case CrushStrengthDistribution::normal: {
      Distribution d{Distribution::Kind::normal, s.mean_strength, s.strength_sd};
      d.lower = s.strength_min;
      return d.draw(rng);
    }
    case CrushStrengthDistribution::weibull:
      break;
  }
  // P(σ ≤ x) = 1 − exp(−(x/σ_0)^m), σ_0 = mean/Γ(1 + 1/m) (docs/model.md §6.2); with the size
  // effect σ_0 ∝ D^(−3/m), the mean applies at D_ref.
  const Distribution d{Distribution::Kind::weibull, s.mean_strength, s.weibull_modulus};
  const double v = d.draw(rng);
  if (!s.size_effect) return v;
  return v * std::pow(2.0 * radius / s.reference_diameter, -3.0 / s.weibull_modulus);
}

double recovered_crush_factor(const CrushingSettings& s, double crush_porosity, double local_porosity) {
  const double fc = s.crushed_stiffness_factor;
  double phi0 = crush_porosity, drop = s.recovery_porosity_drop;
  switch (s.recovery) {
    case CrushRecovery::none:
      return fc;
    case CrushRecovery::absolute:
      phi0 = s.recovery_porosity_initial;
      drop = s.recovery_porosity_initial - s.recovery_porosity_min;
      break;
    case CrushRecovery::relative:
      break;
  }
  // f = f_c + (1 − f_c) clamp((φ0 − φ_loc)/(φ0 − φ_min), 0, 1)         (docs/model.md §6.4)
  return fc + (1.0 - fc) * std::clamp((phi0 - local_porosity) / drop, 0.0, 1.0);
}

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
    for (std::size_t q = 0; q < n; ++q) {
      const double x = p.position[q].x, y = p.position[q].y, r = p.radius[q];
      const long a0 = first(x - r), a1 = last(x + r), b0 = first(y - r), b1 = last(y + r);
      const long home = static_cast<long>(std::floor(y / spacing));
      if (std::max(b1, home) < band_lo || std::min(b0, home) >= band_hi) continue;
      const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
      double total = 0.0;
      for (long i = a0; i <= a1; ++i)
        for (long j = b0; j <= b1; ++j) {
          const double s2 = (point(i) - x) * (point(i) - x) + (point(j) - y) * (point(j) - y);
          if (s2 < r * r) total += 2.0 * std::sqrt(r * r - s2);
        }
      if (total == 0.0) {
        if (home >= band_lo && home < band_hi) cell(static_cast<long>(std::floor(x / spacing)), home) += volume;
        continue;
      }
      for (long i = a0; i <= a1; ++i)
        for (long j = std::max(b0, band_lo); j <= std::min(b1, band_hi - 1); ++j) {
          const double s2 = (point(i) - x) * (point(i) - x) + (point(j) - y) * (point(j) - y);
          if (s2 < r * r) cell(i, j) += volume * (2.0 * std::sqrt(r * r - s2) / total);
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

void CrushingModel::assign_strengths(ParticleStore& particles) {
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (std::isnan(particles.crush_strength[i]))
      particles.crush_strength[i] = crushing_strength(settings, particles.id[i], particles.radius[i]);
  strengths_assigned_below = particles.next_id();
}

void CrushingModel::set_factors(const CrushingTarget& model, std::span<const std::uint32_t> slots,
                                std::span<const double> factors) {
  ParticleStore& p = model.particles;
  std::vector<double> bond_ratio;
  if (settings.scales_bonds) bond_ratio.assign(p.size(), 1.0);
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const std::uint32_t q = slots[k];
    const double before = p.crush_factor[q];
    // stiffness_factor = f_p × (drilling factor): replace the f_p part. For a grain outside the
    // hole the quotient is exactly 1, so stiffness_factor equals f_p bit for bit.
    p.stiffness_factor[q] = p.stiffness_factor[q] / before * factors[k];
    p.crush_factor[q] = factors[k];
    if (settings.scales_bonds) bond_ratio[q] = factors[k] / before;
  }
  if (!settings.scales_bonds) return;
  // crush_scales_bonds (docs/model.md §6.3 option): k̄_n, k̄_s of each bond follow its grains' f_p.
  ContactStore& cs = model.contacts;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    if (cs.bond[c] < 0) continue;
    const double ratio = bond_ratio[cs.a[c]] * bond_ratio[cs.b[c]];
    if (ratio != 1.0) model.bonds.bonds[static_cast<std::size_t>(cs.bond[c])].stiffness_scale *= ratio;
  }
}

const double* CrushingModel::begin_cycle(ParticleStore& p, std::size_t blocks) {
  if (strengths_assigned_below < p.next_id()) assign_strengths(p);
  const std::size_t n = p.size();
  threshold_.resize(n);
  double* threshold = threshold_.data();
  const double* strength = p.crush_strength.data();
  const double* r = p.radius.data();
  const std::uint8_t* flags = p.flags.data();
  constexpr double never = std::numeric_limits<double>::infinity();
  // Crushing force σ_crush,p D_p² of each grain (docs/model.md §6.1); +∞ once crushed (at most
  // once) or while it has no strength.
  for (std::size_t q = 0; q < n; ++q) {
    const double t = strength[q] * 4.0 * r[q] * r[q];
    threshold[q] = has_flag(flags[q], ParticleFlag::crushed) || !(t >= 0.0) ? never : t;
  }
  force_blocks_ = blocks;
  hits_.resize(blocks);
  for (auto& list : hits_) list.clear();
  return threshold;
}

void CrushingModel::check(const CrushingTarget& model) {
  ParticleStore& p = model.particles;
  const double* r = p.radius.data();
  const Vec3* x = p.position.data();
  const double* threshold = threshold_.data();
  const std::size_t blocks = force_blocks_;
  hits_.resize(blocks + model.walls.size());
  for (std::size_t w = 0; w < model.walls.size(); ++w) {
    auto& out = hits_[blocks + w];
    out.clear();
    for (const WallContact& wc : model.walls[w].contacts)
      if (wc.fn > 0.0 && wc.fn >= threshold[wc.slot]) out.push_back({wc.slot, wc.fn});
  }
  // A grain crushes when one contact's compressive normal force reaches σ_crush,p D_p²; F_max is
  // then the largest of those contacts' forces (docs/model.md §6.1), so the force loop need only
  // test each contact against both ends, in its fixed blocks.
  std::vector<Candidate> hits;
  for (const auto& list : hits_) hits.insert(hits.end(), list.begin(), list.end());
  if (hits.empty()) return;
  // By particle id, largest force first: the first entry of each grain is its F_max.
  std::sort(hits.begin(), hits.end(), [&](const Candidate& l, const Candidate& rr) {
    return p.id[l.slot] != p.id[rr.slot] ? p.id[l.slot] < p.id[rr.slot] : l.force > rr.force;
  });
  std::vector<std::uint32_t> slots;
  std::vector<double> f_max;
  for (const Candidate& h : hits)
    if (slots.empty() || slots.back() != h.slot) {
      slots.push_back(h.slot);
      f_max.push_back(h.force);
    }
  // φ_c,p is the local porosity at the moment of crushing (docs/model.md §6.4).
  const std::vector<double> phi =
      local_column_porosity(p, model.domain, platen_separation(model.walls, model.domain), slots,
                            settings.local_porosity_radius, settings.lattice_spacing);
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const std::uint32_t q = slots[k];
    const double diameter = 2.0 * r[q];
    p.flags[q] |= static_cast<std::uint8_t>(ParticleFlag::crushed);
    p.crush_porosity[q] = phi[k];
    events.push_back({model.step, model.time, model.stage_index, p.id[q], x[q], r[q], f_max[k] / (diameter * diameter),
                      p.crush_strength[q]});
  }
  // f_p = f_c (docs/model.md §6.3). The stored shear forces are kept; the Coulomb limit re-applies
  // in the next force evaluation.
  set_factors(model, slots, std::vector<double>(slots.size(), settings.crushed_stiffness_factor));
  for (const std::uint32_t q : slots) p.contact_radius_factor[q] = settings.crushed_radius_factor;
  if (settings.breaks_bonds) {
    // crush_breaks_bonds: the grain's intact bonds are released (state `removed`: not cracks).
    std::vector<std::uint8_t> crushed_now(p.size(), 0);
    for (const std::uint32_t q : slots) crushed_now[q] = 1;
    ContactStore& contacts = model.contacts;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      if (contacts.bond[c] < 0 || !(crushed_now[contacts.a[c]] || crushed_now[contacts.b[c]])) continue;
      model.bonds.bonds[static_cast<std::size_t>(contacts.bond[c])].state = BondState::removed;
      contacts.bond[c] = -1;
    }
  }
}

bool CrushingModel::update_recovery(const CrushingTarget& model) {
  if (settings.recovery == CrushRecovery::none) return false;
  const ParticleStore& p = model.particles;
  std::vector<std::uint32_t> slots;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    if (has_flag(p.flags[i], ParticleFlag::crushed) && p.crush_factor[i] < 1.0) slots.push_back(i);
  if (slots.empty()) return false;
  const std::vector<double> phi =
      local_column_porosity(p, model.domain, platen_separation(model.walls, model.domain), slots,
                            settings.local_porosity_radius, settings.lattice_spacing);
  std::vector<std::uint32_t> rising;
  std::vector<double> factors;
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const std::uint32_t q = slots[k];
    // Ratchet f_p ← max(f_p, f_p,previous) (docs/model.md §6.4).
    const double f = recovered_crush_factor(settings, p.crush_porosity[q], phi[k]);
    if (f > p.crush_factor[q]) {
      rising.push_back(q);
      factors.push_back(f);
    }
  }
  set_factors(model, rising, factors);
  return !rising.empty();
}

}  // namespace dembreak
