// Strength of the Potyondy–Cundall parallel bond (docs/model.md §2.3–2.5, §3.6): a bonded pair of
// equal balls, both with prescribed velocity and spin, is loaded along one of its four modes at a
// constant rate until the bond fails. The failure load is known in closed form from the strength
// and the bond geometry:
//   tension   −F̄_n   = σ̄_c Ā                    (mode tension)
//   shear     |F̄_s|  = τ̄_c Ā                    (mode shear; Coulomb form τ̄_c = c̄ − σ̄ tan φ̄)
//   bending   |M̄_b|  = σ̄_c Ī / (β R̄)            (mode tension; ω_A = −ω_B ⊥ n, no sliding)
//   twist     |M̄_t|  = τ̄_c J̄ / (β R̄)            (mode shear;   ω_A = −ω_B ∥ n)
// The rate is chosen so that failure takes ~2000 steps (one step adds 0.05 % of the failure
// load), and the number of steps to failure is also predicted from the prescribed kinematics
// and k̄_n, k̄_s alone. Tolerance 0.5 % on the load (the brief's), ±1 step on the step count.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "bond_helpers.h"
#include "engine/Simulation.h"
#include "specimen/BondInstaller.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using namespace dembreak::verification;

constexpr double kR = 1e-3;           // ball radius [m]
constexpr double kCement = 20e9;      // Ē_c [Pa] → k̄_n = 1e13 Pa/m
constexpr double kKappa = 5.0;        // κ̄ = k̄_n/k̄_s
constexpr double kHuge = 1e15;        // a strength that never governs [Pa]
constexpr double kStepsToFail = 2000.5;  // failure falls mid-step: no tie at the ≥ test
const Vec3 kNormal = unit(Vec3{1.0, 0.4, -0.3});  // oblique, so no component is special

struct FailureRun {
  bool broke = false;
  int cycles = 0;               // cycles run, the failing one included
  std::uint64_t failing_step = 0;  // sim.step during the failing cycle
  ParallelBond last_intact;     // bond state after the last cycle it survived
  ParallelBond failed;          // bond state in the failing cycle (updated, then failed)
  Vec3 force_on_b_at_failure{};
  Vec3 force_b_at_failure{};    // resultant on ball B in the failing cycle
  Vec3 contact_point{};         // x_c at the positions of the failing cycle
  std::int32_t link_after = 0;  // contacts.bond[0] after the failing cycle
};

/// Cycles until the (single) bond fails, with the velocities already prescribed.
FailureRun run_to_failure(Simulation& sim, int max_cycles) {
  FailureRun r;
  for (int k = 0; k < max_cycles; ++k) {
    const ParallelBond before = sim.bonds.bond(0);
    const Vec3 xa = position_of(sim, 0), xb = position_of(sim, 1);
    const std::uint64_t step = sim.step;
    sim.cycle_once();
    if (sim.bonds.bond(0).state != BondState::intact) {
      r.broke = true;
      r.cycles = k + 1;
      r.failing_step = step;
      r.last_intact = before;
      r.failed = sim.bonds.bond(0);
      r.force_on_b_at_failure = sim.contacts.force_on_b[0];
      r.force_b_at_failure = sim.particles.force[slot_of(sim, 1)];
      const Vec3 n = unit(xb - xa);
      const double overlap = 2.0 * kR - norm(xb - xa);
      r.contact_point = xa + (kR - 0.5 * overlap) * n;
      r.link_after = sim.contacts.bond[0];
      return r;
    }
  }
  return r;
}

/// Checks common to every failure: one event with the right ids, step, mode and point, and a
/// bond that exerts nothing in its failing cycle (docs/model.md §3.6) and stays broken.
void check_event(Simulation& sim, const FailureRun& r, BondState mode) {
  ASSERT_TRUE(r.broke) << "bond did not fail";
  ASSERT_EQ(sim.bonds.breaks.size(), 1u);
  const BondBreak& e = sim.bonds.breaks[0];
  EXPECT_EQ(e.mode, mode);
  EXPECT_EQ(r.failed.state, mode);
  EXPECT_EQ(e.step, r.failing_step);
  EXPECT_EQ(e.id_a, 0u);
  EXPECT_EQ(e.id_b, 1u);
  EXPECT_LT(norm(e.point - r.contact_point), 1e-12) << "crack position is not the contact point";
  EXPECT_EQ(r.link_after, -1) << "the failed bond is still linked to its contact";
  // The linear contact is open (gap), and the failing bond exerts nothing in that cycle.
  EXPECT_EQ(norm(r.force_on_b_at_failure), 0.0);
  EXPECT_EQ(norm(r.force_b_at_failure), 0.0);
  // No re-bonding, no second event.
  sim.cycle(50);
  EXPECT_EQ(sim.bonds.breaks.size(), 1u);
  EXPECT_EQ(sim.bonds.intact_count(), 0u);
  EXPECT_EQ(norm(sim.contacts.force_on_b[0]), 0.0);
}

/// Checks the failure load: below it at the last intact step, at or above it when failing, and
/// within `tol` relative both times.
void check_load(const char* what, double last_intact, double failing, double expected, double tol = 5e-3) {
  std::printf("  %s: failure load %.6e, last intact %.6e (%.2e rel), failing %.6e (%+.2e rel)\n", what, expected,
              last_intact, last_intact / expected - 1.0, failing, failing / expected - 1.0);
  EXPECT_LT(last_intact, expected) << what;
  EXPECT_GE(failing, expected * (1.0 - 1e-12)) << what;
  EXPECT_NEAR(last_intact / expected, 1.0, tol) << what;
  EXPECT_NEAR(failing / expected, 1.0, tol) << what;
}

Simulation make_pair(const BondSettings& bs, double gap = 1e-9) {
  Simulation sim;
  PairSpec ps;
  ps.radius = kR;
  ps.normal = kNormal;
  ps.gap = gap;
  const BondInstallReport rep = build_bonded_pair(sim, ps, bs);
  EXPECT_EQ(rep.installed, 1u);
  return sim;
}

TEST(verificationParallelBondStrength, PureTension) {
  const SingleThread one_thread;
  const double lambda = 0.8, sigma_c = 5e6;
  Simulation sim = make_pair(constant_bond(kCement, kKappa, lambda, sigma_c, kHuge));
  ASSERT_EQ(sim.bonds.size(), 1u);
  const auto bc = BondConstants::of(kR, kR, lambda, kCement, kKappa);
  const double dt = sim.integration.fixed_timestep;
  // Separation at failure σ̄_c/k̄_n, reached after kStepsToFail increments v Δt.
  const double v = sigma_c / bc.kn / (kStepsToFail * dt);
  velocity_of(sim, 1) = v * kNormal;
  const FailureRun r = run_to_failure(sim, 10000);
  check_event(sim, r, BondState::broken_tension);
  const double expected = sigma_c * bc.area;  // −F̄_n = σ̄_c Ā
  check_load("tension -Fn [N]", -r.last_intact.fn, -r.failed.fn, expected);
  // Independent of the bond's stored state: the prescribed separation reaches σ̄_c/k̄_n.
  EXPECT_NEAR(r.cycles, std::ceil(kStepsToFail), 1.0);
  const BondBreak& e = sim.bonds.breaks[0];
  EXPECT_NEAR(e.sigma_max / sigma_c, 1.0, 1e-3);
  EXPECT_LT(e.tau_max, 1e-9 * sigma_c);  // no shear, no twist
  EXPECT_DOUBLE_EQ(e.radius_multiplier, lambda);
}

TEST(verificationParallelBondStrength, PureShear) {
  const SingleThread one_thread;
  const double lambda = 0.8, tau_c = 2e6;
  Simulation sim = make_pair(constant_bond(kCement, kKappa, lambda, kHuge, tau_c));
  ASSERT_EQ(sim.bonds.size(), 1u);
  const auto bc = BondConstants::of(kR, kR, lambda, kCement, kKappa);
  const double dt = sim.integration.fixed_timestep;
  // B slides along t ⊥ n without spin; the shear displacement at failure is τ̄_c/k̄_s = 1e-6 m
  // (1e-3 R), so the normal turns by 5e-4 rad and |V_s| = v cos α differs from v by 1e-7.
  const Vec3 t = perpendicular(kNormal);
  const double v = tau_c / bc.ks / (kStepsToFail * dt);
  velocity_of(sim, 1) = v * t;
  const FailureRun r = run_to_failure(sim, 10000);
  check_event(sim, r, BondState::broken_shear);
  const double expected = tau_c * bc.area;  // |F̄_s| = τ̄_c Ā
  check_load("shear |Fs| [N]", norm(r.last_intact.fs), norm(r.failed.fs), expected);
  EXPECT_NEAR(r.cycles, std::ceil(kStepsToFail), 1.0);
  EXPECT_NEAR(sim.bonds.breaks[0].tau_max / tau_c, 1.0, 1e-3);
  // The shear force opposes B's motion.
  EXPECT_LT(dot(unit(r.failed.fs), t), -1.0 + 1e-6);
}

// Coulomb shear strength τ̄_c = c̄ − σ̄ tan φ̄ (PFC 5 form, docs/model.md §2.4): pre-load the bond
// in tension (σ̄ > 0 weakens it) or compression (σ̄ < 0 strengthens it), then shear it.
void run_coulomb(double sigma_pre) {
  const SingleThread one_thread;
  const double lambda = 0.7, cohesion = 4e6, phi_deg = 30.0;
  Simulation sim = make_pair(constant_bond(kCement, kKappa, lambda, kHuge, cohesion, 1.0, phi_deg));
  ASSERT_EQ(sim.bonds.size(), 1u);
  const auto bc = BondConstants::of(kR, kR, lambda, kCement, kKappa);
  const double dt = sim.integration.fixed_timestep;
  const double tan_phi = std::tan(phi_deg * std::numbers::pi / 180.0);
  // Phase 1: separate by σ̄/k̄_n in 500 steps (compression closes the 1 nm gap: the linear
  // contact then also acts, which does not change the bond).
  const int pre_steps = 500;
  velocity_of(sim, 1) = (sigma_pre / bc.kn / (pre_steps * dt)) * kNormal;
  sim.cycle(pre_steps);
  velocity_of(sim, 1) = Vec3{};
  sim.cycle_once();
  ASSERT_EQ(sim.bonds.bond(0).state, BondState::intact);
  const double sigma_now = -sim.bonds.bond(0).fn / bc.area;
  EXPECT_NEAR(sigma_now / sigma_pre, 1.0, 1e-9);
  const double strength = cohesion - sigma_pre * tan_phi;
  // Phase 2: shear to failure.
  const Vec3 t = perpendicular(kNormal);
  const double v = strength / bc.ks / (kStepsToFail * dt);
  velocity_of(sim, 1) = v * t;
  const FailureRun r = run_to_failure(sim, 10000);
  ASSERT_TRUE(r.broke);
  ASSERT_EQ(sim.bonds.breaks.size(), 1u);
  EXPECT_EQ(sim.bonds.breaks[0].mode, BondState::broken_shear);
  // The geometric rotation of the normal adds σ̄ ~ k̄_n U_s²/(4R) ≈ 2e3 Pa: use the failing
  // state's own σ̄ for the exact strength, and the nominal one for the 0.5 % check.
  const double sigma_fail = -r.failed.fn / bc.area;
  EXPECT_NEAR(sigma_fail / sigma_pre, 1.0, 1e-2);
  const double expected = (cohesion - sigma_fail * tan_phi) * bc.area;
  check_load("Coulomb |Fs| [N]", norm(r.last_intact.fs), norm(r.failed.fs), expected);
  EXPECT_NEAR(norm(r.failed.fs) / (strength * bc.area), 1.0, 5e-3);
  // Steps to failure from the kinematics, with the strength at the failing σ̄ (in compression
  // the geometric drift of σ̄ lowers the strength by 0.2 %, i.e. 4 steps).
  EXPECT_NEAR(r.cycles, std::ceil(expected / bc.area / (bc.ks * v * dt)), 1.0);
}

TEST(verificationParallelBondStrength, CoulombShearUnderTension) { run_coulomb(+2e6); }
TEST(verificationParallelBondStrength, CoulombShearUnderCompression) { run_coulomb(-2e6); }

// Pure bending by opposite spins about b ⊥ n (docs/model.md §3.6): the contact point does not slide
// (V = 0 exactly for equal balls), so F̄_s = 0 and only M̄_b grows, by k̄_n Ī · 2Ω Δt per step.
// A small λ̄ = 0.3 is used on purpose: under this loading even a thin bond fails in tension.
void run_bending(double beta) {
  const SingleThread one_thread;
  const double lambda = 0.3, sigma_c = 5e6;
  Simulation sim = make_pair(constant_bond(kCement, kKappa, lambda, sigma_c, kHuge, beta));
  ASSERT_EQ(sim.bonds.size(), 1u);
  const auto bc = BondConstants::of(kR, kR, lambda, kCement, kKappa);
  const double dt = sim.integration.fixed_timestep;
  const double m_fail = sigma_c * bc.inertia / (beta * bc.rbar);  // |M̄_b| = σ̄_c Ī/(β R̄)
  const double theta_fail = m_fail / (bc.kn * bc.inertia);        // relative rotation at failure
  const double omega = theta_fail / (2.0 * kStepsToFail * dt);
  const Vec3 b = perpendicular(kNormal);
  spin_of(sim, 0) = omega * b;
  spin_of(sim, 1) = -(omega * b);
  const FailureRun r = run_to_failure(sim, 20000);
  check_event(sim, r, BondState::broken_tension);
  char label[64];
  std::snprintf(label, sizeof label, "bending beta=%.1f |Mb| [N m]", beta);
  check_load(label, norm(r.last_intact.mb), norm(r.failed.mb), m_fail);
  EXPECT_NEAR(r.cycles, std::ceil(kStepsToFail), 1.0);
  EXPECT_EQ(norm(r.failed.fs), 0.0) << "opposite spins must not slide the contact point";
  EXPECT_LT(std::abs(r.failed.fn), 1e-12 * sigma_c * bc.area);
  EXPECT_LT(std::abs(dot(r.failed.mb, kNormal)), 1e-12 * norm(r.failed.mb));
  EXPECT_NEAR(sim.bonds.breaks[0].sigma_max / sigma_c, 1.0, 1e-3);
}

TEST(verificationParallelBondStrength, PureBending) { run_bending(1.0); }
TEST(verificationParallelBondStrength, PureBendingMomentFactorHalf) { run_bending(0.5); }

// Pure twist by opposite spins about n: only M̄_t grows, by k̄_s J̄ · 2Ω Δt per step.
void run_twist(double beta) {
  const SingleThread one_thread;
  const double lambda = 0.6, tau_c = 3e6;
  Simulation sim = make_pair(constant_bond(kCement, kKappa, lambda, kHuge, tau_c, beta));
  ASSERT_EQ(sim.bonds.size(), 1u);
  const auto bc = BondConstants::of(kR, kR, lambda, kCement, kKappa);
  const double dt = sim.integration.fixed_timestep;
  const double m_fail = tau_c * bc.polar / (beta * bc.rbar);  // |M̄_t| = τ̄_c J̄/(β R̄)
  const double theta_fail = m_fail / (bc.ks * bc.polar);
  const double omega = theta_fail / (2.0 * kStepsToFail * dt);
  spin_of(sim, 0) = omega * kNormal;
  spin_of(sim, 1) = -(omega * kNormal);
  const FailureRun r = run_to_failure(sim, 20000);
  check_event(sim, r, BondState::broken_shear);
  char label[64];
  std::snprintf(label, sizeof label, "twist beta=%.1f |Mt| [N m]", beta);
  check_load(label, std::abs(r.last_intact.mt), std::abs(r.failed.mt), m_fail);
  EXPECT_NEAR(r.cycles, std::ceil(kStepsToFail), 1.0);
  EXPECT_LT(norm(r.failed.fs), 1e-9 * tau_c * bc.area);
  EXPECT_LT(norm(r.failed.mb), 1e-9 * m_fail);
  EXPECT_NEAR(sim.bonds.breaks[0].tau_max / tau_c, 1.0, 1e-3);
}

TEST(verificationParallelBondStrength, PureTwist) { run_twist(1.0); }
TEST(verificationParallelBondStrength, PureTwistMomentFactorHalf) { run_twist(0.5); }

// Rotating one ball about its own centre (docs/model.md §3.6, last item) also slides the contact
// point by R θ: τ̄ = k̄_s R θ against σ̄ = k̄_n R̄ θ from bending, so a thin bond (λ̄ < σ̄_c/(κ̄ τ̄_c)
// = 0.2 here) fails in shear, at θ = τ̄_c/(k̄_s (R + g/2)), while a thick one fails in tension at
// θ = σ̄_c/(β k̄_n R̄).
void run_single_ball_rotation(double lambda, BondState expected_mode) {
  const SingleThread one_thread;
  const double strength = 5e6, gap = 1e-9;
  Simulation sim = make_pair(constant_bond(kCement, kKappa, lambda, strength, strength), gap);
  ASSERT_EQ(sim.bonds.size(), 1u);
  const auto bc = BondConstants::of(kR, kR, lambda, kCement, kKappa);
  const double dt = sim.integration.fixed_timestep;
  const double arm = kR + 0.5 * gap;  // |x_c − x_B|
  const double theta_shear = strength / (bc.ks * arm);
  const double theta_tension = strength / (bc.kn * bc.rbar);
  const double theta_fail = std::min(theta_shear, theta_tension);
  ASSERT_EQ(expected_mode == BondState::broken_shear, theta_shear < theta_tension) << "test set-up";
  const Vec3 b = perpendicular(kNormal);
  spin_of(sim, 1) = (theta_fail / (kStepsToFail * dt)) * b;
  const FailureRun r = run_to_failure(sim, 20000);
  check_event(sim, r, expected_mode);
  EXPECT_NEAR(r.cycles, std::ceil(kStepsToFail), 1.0);
  // Both stresses grow together: check each against its closed form at the failing step.
  const double theta = theta_fail / kStepsToFail * r.cycles;
  const BondBreak& e = sim.bonds.breaks[0];
  std::printf("  single-ball rotation, lambda %.2f: theta %.4e rad, tau_max %.6e (k_s R theta %.6e), "
              "sigma_max %.6e (k_n Rbar theta %.6e)\n",
              lambda, theta, e.tau_max, bc.ks * arm * theta, e.sigma_max, bc.kn * bc.rbar * theta);
  EXPECT_NEAR(e.tau_max / (bc.ks * arm * theta), 1.0, 1e-6);
  EXPECT_NEAR(e.sigma_max / (bc.kn * bc.rbar * theta), 1.0, 1e-6);
  if (expected_mode == BondState::broken_shear) {
    check_load("single-ball rotation |Fs| [N]", norm(r.last_intact.fs), norm(r.failed.fs), strength * bc.area);
  } else {
    check_load("single-ball rotation |Mb| [N m]", norm(r.last_intact.mb), norm(r.failed.mb),
               strength * bc.inertia / bc.rbar);
  }
}

TEST(verificationParallelBondStrength, SingleBallRotationThinBondFailsInShear) {
  run_single_ball_rotation(0.1, BondState::broken_shear);
}
TEST(verificationParallelBondStrength, SingleBallRotationThickBondFailsInTension) {
  run_single_ball_rotation(0.5, BondState::broken_tension);
}

// The same tension test across a periodic boundary: the pair straddles the x face of the cell, so
// the branch vector comes from the minimum image, for the installer and for the force loop.
TEST(verificationParallelBondStrength, PureTensionAcrossPeriodicBoundary) {
  const SingleThread one_thread;
  const double lambda = 0.8, sigma_c = 5e6, len = 10e-3, gap = 1e-9;
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 7e9;
  sim.integration.local_damping = 0.0;
  sim.integration.fixed_timestep = 1e-8;
  sim.domain.lo = Vec3{0, 0, 0};
  sim.domain.hi = Vec3{len, len, len};
  sim.domain.periodic = {true, true, true};
  ParticleInit p;
  p.radius = kR;
  p.density = 2650.0;
  p.flags = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
  p.position = Vec3{len - 0.9e-3, 5e-3, 5e-3};
  sim.particles.add(p);
  p.position = Vec3{len - 0.9e-3, 5e-3, 5e-3} + (2.0 * kR + gap) * kNormal;  // x beyond the cell
  sim.particles.add(p);
  BondSettings bs = constant_bond(kCement, kKappa, lambda, sigma_c, kHuge);
  bs.gap_tolerance = 2.0 * gap;
  Random rng(2);
  ASSERT_EQ(install_bonds(sim, bs, rng).installed, 1u);
  ASSERT_LT(position_of(sim, 1).x, 0.5 * len) << "B should have been wrapped into the cell";
  const auto bc = BondConstants::of(kR, kR, lambda, kCement, kKappa);
  const double v = sigma_c / bc.kn / (kStepsToFail * 1e-8);
  velocity_of(sim, 1) = v * kNormal;
  ParallelBond last{};
  int cycles = 0;
  while (sim.bonds.bond(0).state == BondState::intact && cycles < 10000) {
    last = sim.bonds.bond(0);
    sim.cycle_once();
    ++cycles;
  }
  ASSERT_EQ(sim.bonds.breaks.size(), 1u);
  EXPECT_EQ(sim.bonds.breaks[0].mode, BondState::broken_tension);
  check_load("periodic tension -Fn [N]", -last.fn, -sim.bonds.bond(0).fn, sigma_c * bc.area);
  EXPECT_NEAR(cycles, std::ceil(kStepsToFail), 1.0);
}

// Tension is tested before shear (docs/model.md §2.4): a step that exceeds both strengths fails in
// tension. Tension and shear loads grow together so that both are exceeded in the same step.
TEST(verificationParallelBondStrength, TensionTestedBeforeShear) {
  const SingleThread one_thread;
  const double lambda = 0.8, strength = 5e6;
  Simulation sim = make_pair(constant_bond(kCement, kKappa, lambda, strength, strength));
  const auto bc = BondConstants::of(kR, kR, lambda, kCement, kKappa);
  const double dt = sim.integration.fixed_timestep;
  // One step reaching 1.5× both strengths: ΔU_n = 1.5 σ̄_c/k̄_n, ΔU_s = 1.5 τ̄_c/k̄_s.
  const Vec3 t = perpendicular(kNormal);
  velocity_of(sim, 1) = (1.5 * strength / bc.kn / dt) * kNormal + (1.5 * strength / bc.ks / dt) * t;
  sim.cycle_once();
  ASSERT_EQ(sim.bonds.breaks.size(), 1u);
  EXPECT_EQ(sim.bonds.breaks[0].mode, BondState::broken_tension);
  EXPECT_GT(sim.bonds.breaks[0].sigma_max, strength);
  EXPECT_GT(sim.bonds.breaks[0].tau_max, strength);
}

}  // namespace
