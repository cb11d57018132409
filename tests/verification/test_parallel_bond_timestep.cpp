// Critical time step with parallel bonds (docs/model.md §3.4): each bond adds max(k̄_n, k̄_s) Ā to
// both balls' translational stiffness and max(k̄_n Ī, k̄_s J̄) + k̄_s Ā R_p² to their rotational
// stiffness, and Δt = s · min_p min(sqrt(m_p/k_p^t), sqrt(I_p/k_p^r)) must be recomputed
// "whenever stiffnesses change" — in particular right after bonds are installed, which is what
// the app does (stage/BondStage.cpp: install_bonds(); update_time_step()).
//
// The model: a straight chain of 10 equal balls with a 10 µm gap (linear contacts open) bonded
// with Ē_c = 20 GPa, λ̄ = 1: an interior ball has two bonds, so
//   k^t = 2 k̄_n Ā,  k^r = 2 (k̄_n Ī + k̄_s Ā R²)      (κ̄ = 5: k̄_n Ī > k̄_s J̄)
// and the expected Δt (computed here) is 0.8 · min(sqrt(m/k^t), sqrt(I/k^r)) = 3.17e-7 s.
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

constexpr int kN = 10;
constexpr double kR = 1e-3, kGap = 1e-5, kL = 2.0 * kR + kGap, kRho = 2650.0;
constexpr double kCement = 20e9, kKappa = 5.0;

void build_chain(Simulation& sim) {
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 7e9;
  sim.integration.local_damping = 0.0;
  sim.domain.lo = Vec3{-0.1, -0.1, -0.1};
  sim.domain.hi = Vec3{0.1, 0.1, 0.1};
  ParticleInit p;
  p.radius = kR;
  p.density = kRho;
  for (int i = 0; i < kN; ++i) {
    p.position = Vec3{i * kL, 0.0, 0.0};
    sim.particles.add(p);
  }
  // Cycle once unbonded first, as a real run does (packing, expansion) before bonding.
  sim.cycle_once();
  BondSettings bs = constant_bond(kCement, kKappa, 1.0, 1e15, 1e15);
  bs.gap_tolerance = 2.0 * kGap;
  Random rng(5);
  ASSERT_EQ(install_bonds(sim, bs, rng).installed, static_cast<std::size_t>(kN - 1));
}

double expected_dt() {
  const auto bc = BondConstants::of(kR, kR, 1.0, kCement, kKappa);
  const double m = ball_mass(kR, kRho), inertia = 0.4 * m * kR * kR;
  const double kt = 2.0 * std::max(bc.kn, bc.ks) * bc.area;
  const double kr = 2.0 * (std::max(bc.kn * bc.inertia, bc.ks * bc.polar) + bc.ks * bc.area * kR * kR);
  return 0.8 * std::min(std::sqrt(m / kt), std::sqrt(inertia / kr));
}

// The time step estimated right after install_bonds() must already include the new bonds.
TEST(verificationParallelBondTimeStep, UpdateRightAfterInstallSeesNewBonds) {
  const SingleThread one_thread;
  Simulation sim;
  build_chain(sim);
  sim.update_time_step();  // what the bond stage (stage/BondStage.cpp) does after install_bonds()
  std::printf("  dt after install_bonds + update_time_step: %.4e s (expected %.4e s)\n", sim.dt, expected_dt());
  EXPECT_NEAR(sim.dt / expected_dt(), 1.0, 1e-9);
  // Symptom: a small transverse kick must stay small over the next 100 cycles (undamped).
  for (std::uint32_t s = 0; s < sim.particles.size(); ++s)
    sim.particles.velocity[s] = Vec3{0.0, 1e-3 * static_cast<double>(sim.particles.id[s] % 2), 0.0};
  const double ke0 = sim.kinetic_energy();
  sim.cycle(99);
  std::printf("  kinetic energy after 99 cycles: %.3e x initial\n", sim.kinetic_energy() / ke0);
  EXPECT_LT(sim.kinetic_energy(), 10.0 * ke0);
}

// Once the bonds are linked (next rebuild), the estimate includes them exactly as §3.4 says.
TEST(verificationParallelBondTimeStep, EstimateIncludesLinkedBonds) {
  const SingleThread one_thread;
  Simulation sim;
  build_chain(sim);
  sim.refresh_neighbors();
  sim.update_time_step();
  std::printf("  dt with linked bonds: %.6e s (expected %.6e s)\n", sim.dt, expected_dt());
  EXPECT_NEAR(sim.dt / expected_dt(), 1.0, 1e-9);
  // And a cycle keeps it (the periodic re-estimate sees the same bonds).
  sim.cycle(100);
  EXPECT_NEAR(sim.dt / expected_dt(), 1.0, 1e-6);
}

}  // namespace
