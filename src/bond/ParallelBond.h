#pragma once
// Potyondy–Cundall parallel bond (docs/model.md §2): a cement cylinder of radius R̄ = λ̄ min(R_A, R_B)
// acting in parallel with the linear contact, carrying normal and shear force and twisting and
// bending moment, updated incrementally and failing in tension or shear.
#include <algorithm>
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
/// using Ā/Ī = 4/R̄² and R̄/J̄ = 2/(Ā R̄), and compared squared where both sides are ≥ 0. Straight-line
/// code on the bond's values, returning the BondState as a 64-bit code so that the force loop's
/// bond pass vectorises with one element size.
inline std::int64_t bond_failure_code(double fn, const Vec3& fs, double mt, const Vec3& mb, double radius,
                                      double tensile_strength, double cohesion, double tan_friction,
                                      double moment_factor) {
  const double a = std::numbers::pi * radius * radius, r = radius;
  // Tension: β|M̄_b| 4/R̄ ≥ σ̄_c Ā + F̄_n   ⇔  (4β)²|M̄_b|² ≥ (σ̄_c Ā + F̄_n)² R̄² when the right side is > 0.
  const double t_rhs = tensile_strength * a + fn;
  const double t_lhs = 4.0 * moment_factor;
  const bool tension = (t_rhs <= 0.0) | (t_lhs * t_lhs * norm2(mb) >= t_rhs * t_rhs * r * r);
  // Shear: |F̄_s| R̄ ≥ τ̄_c Ā R̄ − 2β|M̄_t|, with τ̄_c Ā = c̄ Ā − min(−F̄_n, σ̄_c Ā) tan φ̄.
  const double tau_a = cohesion * a - std::min(-fn, tensile_strength * a) * tan_friction;
  const double s_rhs = tau_a * r - 2.0 * moment_factor * std::abs(mt);
  const bool shear = (s_rhs <= 0.0) | (norm2(fs) * r * r >= s_rhs * s_rhs);
  return tension ? std::int64_t{static_cast<std::uint8_t>(BondState::broken_tension)}
                 : (shear ? std::int64_t{static_cast<std::uint8_t>(BondState::broken_shear)}
                          : std::int64_t{static_cast<std::uint8_t>(BondState::intact)});
}

inline BondState bond_failure(const ParallelBond& b, double moment_factor) {
  return static_cast<BondState>(bond_failure_code(b.fn, b.fs, b.mt, b.mb, b.radius, b.tensile_strength, b.cohesion,
                                                  b.tan_friction, moment_factor));
}

/// The state of one bond that the incremental update of §2.3 changes, and its constants.
struct BondUpdateState {
  double fn;
  Vec3 fs;
  double mt;
  Vec3 mb;
  Vec3 normal;
};

/// Incremental update of §2.3 on the bond's values (straight-line code, so that it vectorises):
/// the stored F̄_s and M̄_b are turned into the new contact plane, then the four increments added.
/// `kn`, `ks` are k̄_n, k̄_s with the stiffness multiplier applied.
inline void update_bond_state(BondUpdateState& s, double radius, double kn, double ks, const Vec3& n,
                              const Vec3& spin_dt, double dun, const Vec3& dus, const Vec3& dtheta) {
  s.fs = rotate_into_plane_selected(s.fs, s.normal, n, spin_dt);
  s.mb = rotate_into_plane_selected(s.mb, s.normal, n, spin_dt);
  s.normal = n;
  const double a = std::numbers::pi * radius * radius, i = 0.25 * a * radius * radius, j = 2.0 * i;
  const double dtheta_n = dot(dtheta, n);
  const Vec3 dtheta_s = dtheta - dtheta_n * n;
  s.fn -= kn * a * dun;
  s.fs -= (ks * a) * dus;
  s.mt -= ks * j * dtheta_n;
  s.mb -= (kn * i) * dtheta_s;
}

/// Incremental update of an intact bond (§2.3) followed by the failure test (§2.4). Returns the
/// new state; a bond that fails here exerts nothing in this cycle (§3.6). `stresses` is filled
/// only when the bond fails (for the crack log). The force loop runs the same two steps on the
/// columns of BondStore.
/// `dun` = ΔU_n (> 0 separating), `dus` = ΔU_s, `dtheta` = (ω_B − ω_A) Δt.
inline BondState update_parallel_bond(ParallelBond& b, const Vec3& n, const Vec3& spin_dt, double dun, const Vec3& dus,
                                      const Vec3& dtheta, double moment_factor, BondStresses& stresses) {
  BondUpdateState s{b.fn, b.fs, b.mt, b.mb, b.normal};
  update_bond_state(s, b.radius, b.kn * b.stiffness_scale, b.ks * b.stiffness_scale, n, spin_dt, dun, dus, dtheta);
  b.fn = s.fn;
  b.fs = s.fs;
  b.mt = s.mt;
  b.mb = s.mb;
  b.normal = s.normal;
  const BondState state = bond_failure(b, moment_factor);
  if (state != BondState::intact) stresses = bond_stresses(b, moment_factor);
  return state;
}

}  // namespace dembreak
