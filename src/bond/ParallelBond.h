#pragma once
// Potyondy–Cundall parallel bond (docs/model.md §2): a cement cylinder of radius R̄ = λ̄ min(R_A, R_B)
// acting in parallel with the linear contact, carrying normal and shear force and twisting and
// bending moment, updated incrementally and failing in tension or shear.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "contact/ShearRotation.h"
#include "core/Vec3.h"

namespace dembreak {

enum class BondState : std::uint8_t { intact = 0, broken_tension = 1, broken_shear = 2, removed = 3 };

struct ParallelBond {
  std::uint64_t id_a = 0, id_b = 0;  ///< particle ids, id_a < id_b (A/B roles of docs/model.md §0.3)
  double radius = 0.0;               ///< R̄ [m]
  double radius_multiplier = 1.0;    ///< λ̄
  double kn = 0.0, ks = 0.0;         ///< k̄_n, k̄_s: stiffness per unit area [Pa/m] (§2.2)
  double tensile_strength = 0.0;     ///< σ̄_c [Pa]
  double cohesion = 0.0;             ///< c̄ [Pa]; shear strength τ̄_c = c̄ − σ̄ tan φ̄ (§2.4)
  double tan_friction = 0.0;         ///< tan φ̄
  double stiffness_scale = 1.0;      ///< drilling/crushing multiplier on k̄_n, k̄_s
  // State, zero at installation (§2.3). Vectors are ⊥ normal. F̄_n is compression positive.
  double fn = 0.0;
  Vec3 fs{};
  double mt = 0.0;
  Vec3 mb{};
  Vec3 normal{};
  BondState state = BondState::intact;

  double area() const { return std::numbers::pi * radius * radius; }  // Ā = π R̄²
  double inertia() const { return 0.25 * area() * radius * radius; }  // Ī = π R̄⁴/4
  double polar_inertia() const { return 2.0 * inertia(); }            // J̄ = 2 Ī
};

/// Maximum stresses of docs/model.md §2.4 (σ̄ tension positive).
struct BondStresses {
  double sigma_max = 0.0;
  double tau_max = 0.0;
  double sigma_normal = 0.0;  ///< σ̄ = −F̄_n/Ā, for the Coulomb shear strength
};

inline BondStresses bond_stresses(const ParallelBond& b, double moment_factor) {
  const double a = b.area(), i = b.inertia(), j = b.polar_inertia();
  BondStresses s;
  s.sigma_normal = -b.fn / a;
  // σ̄_max = −F̄_n/Ā + β|M̄_b|R̄/Ī,  τ̄_max = |F̄_s|/Ā + β|M̄_t|R̄/J̄   (§2.4)
  s.sigma_max = s.sigma_normal + moment_factor * norm(b.mb) * b.radius / i;
  s.tau_max = norm(b.fs) / a + moment_factor * std::abs(b.mt) * b.radius / j;
  return s;
}

/// Shear strength τ̄_c = c̄ − σ̄ tan φ̄ with σ̄ capped at σ̄_c on the tensile side (PFC 5 form;
/// φ̄ = 0 reproduces PFC 4's constant τ̄_c).
inline double bond_shear_strength(const ParallelBond& b, double sigma_normal) {
  const double s = std::min(sigma_normal, b.tensile_strength);
  return b.cohesion - s * b.tan_friction;
}

/// Failure test of docs/model.md §2.4 without square roots or divisions (the update runs on every
/// bonded contact every step): σ̄_max ≥ σ̄_c and τ̄_max ≥ τ̄_c are multiplied through by Ā (and R̄),
/// using Ā/Ī = 4/R̄² and R̄/J̄ = 2/(Ā R̄), and compared squared where both sides are ≥ 0.
inline BondState bond_failure(const ParallelBond& b, double moment_factor) {
  const double a = b.area(), r = b.radius;
  // Tension: β|M̄_b| 4/R̄ ≥ σ̄_c Ā + F̄_n   ⇔  (4β)²|M̄_b|² ≥ (σ̄_c Ā + F̄_n)² R̄² when the right side is > 0.
  const double t_rhs = b.tensile_strength * a + b.fn;
  const double t_lhs = 4.0 * moment_factor;
  if (t_rhs <= 0.0 || t_lhs * t_lhs * norm2(b.mb) >= t_rhs * t_rhs * r * r) return BondState::broken_tension;
  // Shear: |F̄_s| R̄ ≥ τ̄_c Ā R̄ − 2β|M̄_t|, with τ̄_c Ā = c̄ Ā − min(−F̄_n, σ̄_c Ā) tan φ̄.
  const double tau_a = b.cohesion * a - std::min(-b.fn, b.tensile_strength * a) * b.tan_friction;
  const double s_rhs = tau_a * r - 2.0 * moment_factor * std::abs(b.mt);
  if (s_rhs <= 0.0 || norm2(b.fs) * r * r >= s_rhs * s_rhs) return BondState::broken_shear;
  return BondState::intact;
}

/// Incremental update of an intact bond (§2.3) followed by the failure test (§2.4). Returns the
/// new state; a bond that fails here exerts nothing in this cycle (§3.6). `stresses` is filled
/// only when the bond fails (for the crack log).
/// `dun` = ΔU_n (> 0 separating), `dus` = ΔU_s, `dtheta` = (ω_B − ω_A) Δt.
inline BondState update_parallel_bond(ParallelBond& b, const Vec3& n, const Vec3& spin_dt, double dun, const Vec3& dus,
                                      const Vec3& dtheta, double moment_factor, BondStresses& stresses) {
  b.fs = rotate_into_plane(b.fs, b.normal, n, spin_dt);
  b.mb = rotate_into_plane(b.mb, b.normal, n, spin_dt);
  b.normal = n;
  const double a = b.area(), i = 0.25 * a * b.radius * b.radius, j = 2.0 * i;
  const double kn = b.kn * b.stiffness_scale, ks = b.ks * b.stiffness_scale;
  const double dtheta_n = dot(dtheta, n);
  const Vec3 dtheta_s = dtheta - dtheta_n * n;
  b.fn -= kn * a * dun;
  b.fs -= (ks * a) * dus;
  b.mt -= ks * j * dtheta_n;
  b.mb -= (kn * i) * dtheta_s;
  const BondState state = bond_failure(b, moment_factor);
  if (state != BondState::intact) stresses = bond_stresses(b, moment_factor);
  return state;
}

}  // namespace dembreak
