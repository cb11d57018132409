#include "crushing/CrushingModel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/Distribution.h"
#include "core/Random.h"
#include "drilling/Drilling.h"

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
    if (ratio != 1.0) model.bonds.stiffness_scale[static_cast<std::size_t>(cs.bond[c])] *= ratio;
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
    release_grain_bonds(model.contacts, model.bonds, crushed_now);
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
