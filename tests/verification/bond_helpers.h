#pragma once
// Helpers shared by the parallel-bond verification tests (no test logic here): a bonded pair of
// balls with prescribed or free motion, and the bond constants of docs/model.md §2.1–2.2 computed
// independently of the engine's ParallelBond accessors.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "specimen/BondInstaller.h"
#include "verification_helpers.h"

namespace dembreak::verification {

/// R̄ = λ̄ min(R_A, R_B), Ā = π R̄², Ī = π R̄⁴/4, J̄ = π R̄⁴/2, k̄_n = Ē_c/(R_A + R_B), k̄_s = k̄_n/κ̄.
struct BondConstants {
  double rbar = 0.0, area = 0.0, inertia = 0.0, polar = 0.0, kn = 0.0, ks = 0.0;

  static BondConstants of(double ra, double rb, double lambda, double cement_modulus, double kn_over_ks) {
    BondConstants c;
    c.rbar = lambda * std::min(ra, rb);
    c.area = std::numbers::pi * c.rbar * c.rbar;
    c.inertia = std::numbers::pi * std::pow(c.rbar, 4) / 4.0;
    c.polar = std::numbers::pi * std::pow(c.rbar, 4) / 2.0;
    c.kn = cement_modulus / (ra + rb);
    c.ks = c.kn / kn_over_ks;
    return c;
  }
};

/// Two balls A (id 0) and B (id 1) with surface gap `gap` (< 0: overlap) along `normal`.
struct PairSpec {
  double radius = 1e-3;
  double density = 2650.0;
  double gap = 1e-9;                        ///< surface gap at installation [m]; < 0 = overlap
  Vec3 centre_a{0.3e-3, -0.2e-3, 0.1e-3};  ///< off the origin on purpose
  Vec3 normal{1.0, 0.0, 0.0};              ///< A → B (normalised here)
  double contact_modulus = 7e9;             ///< E_c of the pfc4 linear contact
  double timestep = 1e-8;                   ///< fixed Δt [s]
  bool fix_a = true, fix_b = true;          ///< fixed_velocity flags
};

/// Sets up `sim` with the pair, no damping, no friction, no walls, and bonds it: every pair within
/// the gap tolerance max(0, 2·gap) is bonded, so `bs.gap_tolerance` is overridden. Returns the
/// installer's report (the caller asserts one bond).
inline BondInstallReport build_bonded_pair(Simulation& sim, const PairSpec& ps, BondSettings bs) {
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = ps.contact_modulus;
  sim.contact_law.linear.kn_over_ks = 5.0;
  sim.integration.local_damping = 0.0;
  sim.integration.fixed_timestep = ps.timestep;
  sim.domain.lo = Vec3{-0.1, -0.1, -0.1};
  sim.domain.hi = Vec3{0.1, 0.1, 0.1};
  const Vec3 n = unit(ps.normal);
  ParticleInit p;
  p.radius = ps.radius;
  p.density = ps.density;
  p.friction = 0.0;
  p.position = ps.centre_a;
  p.flags = ps.fix_a ? static_cast<std::uint8_t>(ParticleFlag::fixed_velocity) : std::uint8_t{0};
  sim.particles.add(p);
  p.position = ps.centre_a + (2.0 * ps.radius + ps.gap) * n;
  p.flags = ps.fix_b ? static_cast<std::uint8_t>(ParticleFlag::fixed_velocity) : std::uint8_t{0};
  sim.particles.add(p);
  bs.gap_tolerance = std::max(0.0, 2.0 * ps.gap);
  Random rng(7);
  return install_bonds(sim, bs, rng);
}

/// Bond settings with constant strengths and radius multiplier.
inline BondSettings constant_bond(double cement_modulus, double kn_over_ks, double lambda, double tensile,
                                  double cohesion, double moment_factor = 1.0, double friction_deg = 0.0) {
  BondSettings bs;
  bs.cement_modulus = cement_modulus;
  bs.kn_over_ks = kn_over_ks;
  bs.moment_factor = moment_factor;
  bs.friction_angle_deg = friction_deg;
  bs.tensile_strength = Distribution::constant(tensile);
  bs.cohesion = Distribution::constant(cohesion);
  bs.radius_multiplier = Distribution::constant(lambda);
  return bs;
}

/// Slot of the ball with this id (rebuilds may re-sort the slots).
inline std::uint32_t slot_of(const Simulation& sim, std::uint64_t id) {
  for (std::uint32_t s = 0; s < sim.particles.size(); ++s)
    if (sim.particles.id[s] == id) return s;
  return UINT32_MAX;
}

inline Vec3& velocity_of(Simulation& sim, std::uint64_t id) { return sim.particles.velocity[slot_of(sim, id)]; }
inline Vec3& spin_of(Simulation& sim, std::uint64_t id) { return sim.particles.angular_velocity[slot_of(sim, id)]; }
inline const Vec3& position_of(const Simulation& sim, std::uint64_t id) {
  return sim.particles.position[slot_of(sim, id)];
}

/// Current unit normal from ball `a` to ball `b` (non-periodic).
inline Vec3 normal_between(const Simulation& sim, std::uint64_t a, std::uint64_t b) {
  return unit(position_of(sim, b) - position_of(sim, a));
}

/// A unit vector ⊥ n (any stable choice).
inline Vec3 perpendicular(const Vec3& n) {
  const Vec3 ax = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return unit(cross(n, ax));
}

/// Rodrigues rotation of v by `angle` about the unit axis k.
inline Vec3 rotate_about(const Vec3& v, const Vec3& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return c * v + s * cross(k, v) + (1.0 - c) * dot(k, v) * k;
}

}  // namespace dembreak::verification
