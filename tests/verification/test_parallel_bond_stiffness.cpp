// Stiffness of the parallel bond (docs/model.md §2.2–2.3): after a small prescribed relative
// displacement or rotation of a bonded pair (both balls with fixed velocity and spin), the bond
// carries exactly
//   F̄_n = −k̄_n Ā ΔU_n,  |F̄_s| = k̄_s Ā ΔU_s,  |M̄_t| = k̄_s J̄ θ_n,  |M̄_b| = k̄_n Ī θ_s,
// each opposing the motion of B relative to A, with k̄_n = Ē_c/(R_A + R_B), k̄_s = k̄_n/κ̄ and the
// geometry of §2.1 computed here. The balls receive F̄ on B, −F̄ on A, M̄ + (x_c − x_B) × F̄ on B
// and −M̄ + (x_c − x_A) × (−F̄) on A (§0.3), which conserves angular momentum exactly; the stored
// energy is ½ F̄_n²/(k̄_n Ā) + … (§2.2 spring constants).
//
// Tolerance 1e-6 relative: the update is linear in the increments, so a constant rate sums
// n equal increments (rounding ~n·1e-16 ≈ 1e-14). The only non-rounding deviation is in shear,
// where B's tangential motion turns the normal by α = ΔU_s/(2R) = 5e-5 rad and the tangential
// part of V is v cos α: relative O(α²) ≈ 1e-9. A wrong factor (Ī vs J̄, k̄_n vs k̄_s, R_A + R_B vs
// 2R̄, …) is O(1).
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bond_helpers.h"
#include "engine/Simulation.h"
#include "specimen/BondInstaller.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using namespace dembreak::verification;

constexpr double kRa = 1e-3, kRb = 0.8e-3;  // unequal radii: R̄ from the smaller, k̄_n from the sum
constexpr double kCement = 20e9;
constexpr double kKappa = 2.5;
constexpr double kLambda = 0.7;
constexpr double kHuge = 1e15;
constexpr int kSteps = 100;
const Vec3 kNormal = unit(Vec3{0.3, -1.0, 0.6});

struct Pair {
  Simulation sim;
  BondConstants bc;
  Vec3 xa{}, xb{};  // positions at the start of the last cycle (where its forces were evaluated)
};

/// A bonded pair with radii kRa (A) and kRb (B), gap `gap`, cycled kSteps times under the
/// prescribed (fixed) velocities and spins.
void run(Pair& p, double gap, const Vec3& va, const Vec3& vb, const Vec3& wa, const Vec3& wb) {
  Simulation& sim = p.sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 7e9;
  sim.integration.local_damping = 0.0;
  sim.integration.fixed_timestep = 1e-8;
  sim.domain.lo = Vec3{-0.1, -0.1, -0.1};
  sim.domain.hi = Vec3{0.1, 0.1, 0.1};
  ParticleInit pi;
  pi.density = 2650.0;
  pi.flags = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
  pi.radius = kRa;
  pi.position = Vec3{1e-4, 2e-4, -3e-4};
  sim.particles.add(pi);
  pi.radius = kRb;
  pi.position = Vec3{1e-4, 2e-4, -3e-4} + (kRa + kRb + gap) * kNormal;
  sim.particles.add(pi);
  BondSettings bs = constant_bond(kCement, kKappa, kLambda, kHuge, kHuge);
  bs.gap_tolerance = std::max(0.0, 2.0 * gap);
  Random rng(3);
  ASSERT_EQ(install_bonds(sim, bs, rng).installed, 1u);
  p.bc = BondConstants::of(kRa, kRb, kLambda, kCement, kKappa);
  velocity_of(sim, 0) = va;
  velocity_of(sim, 1) = vb;
  spin_of(sim, 0) = wa;
  spin_of(sim, 1) = wb;
  sim.cycle(kSteps - 1);
  p.xa = position_of(sim, 0);
  p.xb = position_of(sim, 1);
  sim.cycle_once();
  ASSERT_EQ(sim.bonds.bond(0).state, BondState::intact);
}

/// Force and moment balance on the two balls, checked against the bond state alone (the linear
/// contact must be open: gap > 0 and no closing motion).
void check_ball_loads(const Pair& p) {
  const Simulation& sim = p.sim;
  const ParallelBond& b = sim.bonds.bond(0);
  const Vec3 n = unit(p.xb - p.xa);
  const double overlap = kRa + kRb - norm(p.xb - p.xa);
  ASSERT_LT(overlap, 0.0) << "linear contact must stay open";
  const Vec3 xc = p.xa + (kRa - 0.5 * overlap) * n;
  const Vec3 f = b.fn * n + b.fs;      // on B
  const Vec3 m = b.mt * n + b.mb;      // on B
  const Vec3 tb = m + cross(xc - p.xb, f);
  const Vec3 ta = -m + cross(xc - p.xa, -f);
  const std::uint32_t sa = slot_of(sim, 0), sb = slot_of(sim, 1);
  const double fscale = norm(f) + 1e-30, tscale = norm(tb) + norm(ta) + norm(f) * kRa + 1e-30;
  EXPECT_LT(norm(sim.contacts.force_on_b[0] - f), 1e-12 * fscale);
  EXPECT_LT(norm(sim.particles.force[sb] - f), 1e-12 * fscale);
  EXPECT_LT(norm(sim.particles.force[sa] + f), 1e-12 * fscale);
  EXPECT_LT(norm(sim.particles.torque[sb] - tb), 1e-10 * tscale);
  EXPECT_LT(norm(sim.particles.torque[sa] - ta), 1e-10 * tscale);
  // Angular momentum balance about the origin: Σ x × F + T = 0.
  const Vec3 l = cross(p.xa, sim.particles.force[sa]) + sim.particles.torque[sa] + cross(p.xb, sim.particles.force[sb]) +
                 sim.particles.torque[sb];
  EXPECT_LT(norm(l), 1e-10 * (tscale + norm(p.xb) * fscale));
}

TEST(verificationParallelBondStiffness, NormalTension) {
  const SingleThread one_thread;
  Pair p;
  const double du = 1e-7, v = du / (kSteps * 1e-8);
  run(p, 1e-9, Vec3{}, v * kNormal, Vec3{}, Vec3{});
  const ParallelBond& b = p.sim.bonds.bond(0);
  const double expected = p.bc.kn * p.bc.area * du;
  std::printf("  F_n %.9e N, expected -k_n A dU_n = %.9e N\n", b.fn, -expected);
  EXPECT_NEAR(b.fn / -expected, 1.0, 1e-6);
  EXPECT_LT(norm(b.fs), 1e-9 * expected);
  EXPECT_LT(std::abs(b.mt) + norm(b.mb), 1e-9 * expected * kRa);
  check_ball_loads(p);
  // Stored energy ½ k̄_n Ā ΔU_n².
  EXPECT_NEAR(p.sim.strain_energy() / (0.5 * expected * du), 1.0, 1e-6);
}

// Compression closes the 1 nm gap: the linear contact (pfc4: K_n = 4 E_c R_A R_B/(R_A + R_B))
// acts in parallel with the bond; the total force on B is (K_n U_n + F̄_n) n.
TEST(verificationParallelBondStiffness, NormalCompressionInParallelWithLinearContact) {
  const SingleThread one_thread;
  Pair p;
  const double gap = 1e-9, du = -1e-7, v = du / (kSteps * 1e-8);
  run(p, gap, Vec3{}, v * kNormal, Vec3{}, Vec3{});
  const ParallelBond& b = p.sim.bonds.bond(0);
  const double expected = -p.bc.kn * p.bc.area * du;  // compression positive
  EXPECT_NEAR(b.fn / expected, 1.0, 1e-6);
  const double kn_linear = 4.0 * 7e9 * kRa * kRb / (kRa + kRb);  // docs/model.md §1.2 (A)
  const Vec3 n = unit(p.xb - p.xa);
  const double overlap = kRa + kRb - norm(p.xb - p.xa);
  ASSERT_GT(overlap, 0.0);
  const Vec3 f_expected = (kn_linear * overlap + b.fn) * n;
  std::printf("  linear %.6e N + bond %.6e N; force on B %.9e N (expected %.9e N)\n", kn_linear * overlap, b.fn,
              norm(p.sim.contacts.force_on_b[0]), norm(f_expected));
  EXPECT_LT(norm(p.sim.contacts.force_on_b[0] - f_expected), 1e-9 * norm(f_expected));
}

TEST(verificationParallelBondStiffness, Shear) {
  const SingleThread one_thread;
  Pair p;
  const double du = 1e-7, v = du / (kSteps * 1e-8);
  const Vec3 t = perpendicular(kNormal);
  run(p, 1e-9, Vec3{}, v * t, Vec3{}, Vec3{});
  const ParallelBond& b = p.sim.bonds.bond(0);
  const double expected = p.bc.ks * p.bc.area * du;
  std::printf("  |F_s| %.9e N, expected k_s A dU_s = %.9e N\n", norm(b.fs), expected);
  EXPECT_NEAR(norm(b.fs) / expected, 1.0, 1e-6);
  EXPECT_LT(dot(unit(b.fs), t), -1.0 + 1e-6) << "F_s must oppose B's sliding";
  EXPECT_LT(std::abs(dot(b.fs, unit(p.xb - p.xa))), 1e-9 * expected);
  // The normal turns by α, giving ΔU_n ≈ du²/(2 d): F̄_n ~ k̄_n Ā · 3e-12 m, i.e. 3e-5 of F_s.
  EXPECT_LT(std::abs(b.fn), 1e-4 * expected);
  EXPECT_LT(std::abs(b.mt) + norm(b.mb), 1e-9 * expected * kRa);
  check_ball_loads(p);
  EXPECT_NEAR(p.sim.strain_energy() / (0.5 * expected * du), 1.0, 1e-6);
}

TEST(verificationParallelBondStiffness, Twist) {
  const SingleThread one_thread;
  Pair p;
  const double theta = 1e-4, w = theta / (kSteps * 1e-8);
  run(p, 1e-9, Vec3{}, Vec3{}, Vec3{}, w * kNormal);  // B turns about n
  const ParallelBond& b = p.sim.bonds.bond(0);
  const double expected = p.bc.ks * p.bc.polar * theta;
  std::printf("  M_t %.9e N m, expected -k_s J theta_n = %.9e N m\n", b.mt, -expected);
  EXPECT_NEAR(b.mt / -expected, 1.0, 1e-6);
  EXPECT_LT(norm(b.fs) * kRa + norm(b.mb), 1e-9 * expected);
  check_ball_loads(p);
  EXPECT_NEAR(p.sim.strain_energy() / (0.5 * expected * theta), 1.0, 1e-6);
}

TEST(verificationParallelBondStiffness, Bending) {
  const SingleThread one_thread;
  Pair p;
  // Opposite spins about b ⊥ n. For unequal balls equal and opposite spins would slide the
  // contact point by (R_A − R_B) ω t, so the spins are in the ratio ω_A arm_A = ω_B arm_B that
  // keeps the contact-point velocities equal (V = 0); the relative rotation is θ_s = −θ b.
  const double theta = 1e-4;
  const Vec3 b_axis = perpendicular(kNormal);
  const double gap = 1e-9;
  const double arm_a = kRa + 0.5 * gap, arm_b = kRb + 0.5 * gap;
  // θ = (|ω_A| + |ω_B|) t with ω_A arm_a = ω_B arm_b in magnitude.
  const double total_rate = theta / (kSteps * 1e-8);
  const double wa = total_rate * arm_b / (arm_a + arm_b), wb = total_rate * arm_a / (arm_a + arm_b);
  run(p, gap, Vec3{}, Vec3{}, wa * b_axis, -(wb * b_axis));
  const ParallelBond& b = p.sim.bonds.bond(0);
  const double expected = p.bc.kn * p.bc.inertia * theta;
  std::printf("  |M_b| %.9e N m, expected k_n I theta_s = %.9e N m; |F_s| %.3e N\n", norm(b.mb), expected,
              norm(b.fs));
  EXPECT_NEAR(norm(b.mb) / expected, 1.0, 1e-6);
  // Relative rotation of B is −θ b: the moment on B opposes it, +b.
  EXPECT_GT(dot(unit(b.mb), b_axis), 1.0 - 1e-9);
  EXPECT_LT(norm(b.fs), 1e-6 * expected / kRa);
  EXPECT_LT(std::abs(b.fn) + std::abs(b.mt) / kRa, 1e-9 * expected / kRa);
  check_ball_loads(p);
  EXPECT_NEAR(p.sim.strain_energy() / (0.5 * expected * theta), 1.0, 1e-6);
}

// All four modes at once add independently (the update is linear in the increments).
TEST(verificationParallelBondStiffness, CombinedModesSuperpose) {
  const SingleThread one_thread;
  Pair p;
  const double h = kSteps * 1e-8;
  const double dun = 5e-8, dus = 5e-8, th_n = 5e-5, th_s = 5e-5;
  const Vec3 t = perpendicular(kNormal), b_axis = cross(kNormal, t);
  // B translates along n and t and spins about n and −b; A is still. B's spin about −b also
  // moves its contact point, ω_B × (x_c − x_B) = −θ_s/h b × (−arm_B n) = +(θ_s/h) arm_B t, so the
  // shear displacement is (ΔU_s + arm_B θ_s) t. Tolerance 1e-4 for F̄_n and F̄_s: here the normal
  // turns (α ≈ 3e-5) while the gap grows, coupling the modes at O(α) (e.g. ΔU_n gains
  // ΔU_s²/(2d) ≈ 1.4e-5 relative); M̄_t and M̄_b are unaffected to O(α²).
  run(p, 1e-9, Vec3{}, (dun / h) * kNormal + (dus / h) * t, Vec3{}, (th_n / h) * kNormal - (th_s / h) * b_axis);
  const ParallelBond& b = p.sim.bonds.bond(0);
  const double arm_b = kRb + 0.5 * (1e-9 + 0.5 * dun);  // mean arm while the gap grows by dun
  const Vec3 us = dus * t + cross(-th_s * b_axis, -arm_b * kNormal);
  const double fs_expected = p.bc.ks * p.bc.area * norm(us);
  EXPECT_NEAR(b.fn / (-p.bc.kn * p.bc.area * dun), 1.0, 1e-4);
  EXPECT_NEAR(norm(b.fs) / fs_expected, 1.0, 1e-4);
  EXPECT_NEAR(b.mt / (-p.bc.ks * p.bc.polar * th_n), 1.0, 1e-6);
  EXPECT_NEAR(norm(b.mb) / (p.bc.kn * p.bc.inertia * th_s), 1.0, 1e-6);
  std::printf("  combined: Fn %.3e/%.3e, |Fs| %.3e/%.3e, Mt %.3e/%.3e, |Mb| %.3e/%.3e\n", b.fn,
              -p.bc.kn * p.bc.area * dun, norm(b.fs), fs_expected, b.mt, -p.bc.ks * p.bc.polar * th_n, norm(b.mb),
              p.bc.kn * p.bc.inertia * th_s);
}

}  // namespace
