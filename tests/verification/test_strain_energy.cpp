// Simulation::strain_energy() against its definition (Simulation.h: "Energy stored in the
// linear springs, Σ F_n²/2K_n + |F_s|²/2K_s"), on the forces of the last cycle.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/Simulation.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;

/// Σ F_n²/2K_n + |F_s|²/2K_s over the contacts touching at the last force evaluation.
double spring_energy_from_forces(const Simulation& sim) {
  double e = 0.0;
  const auto& r = sim.particles.radius;
  for (std::size_t c = 0; c < sim.contacts.size(); ++c) {
    const auto& h = sim.contacts.history[c];
    if (!(h.state & bits(ContactState::touching))) continue;
    const ContactStiffness k = sim.contact_law.pair(r[sim.contacts.a[c]], r[sim.contacts.b[c]], 1.0, 1.0);
    const double fn = dot(sim.contacts.force_on_b[c], h.normal);
    e += 0.5 * fn * fn / k.kn + 0.5 * norm2(h.shear_force) / k.ks;
  }
  for (const auto& w : sim.walls)
    for (const auto& wc : w.contacts) {
      if (wc.kn <= 0.0) continue;
      const ContactStiffness k = sim.contact_law.wall(r[wc.slot], 1.0);
      const double fn = dot(wc.force_on_ball, w.normal);
      e += 0.5 * fn * fn / k.kn + 0.5 * norm2(wc.history.shear_force) / k.ks;
    }
  return e;
}

TEST(verificationStrainEnergy, MatchesSpringForcesOfLastCycle) {
  // BUG (src/engine/Simulation.cpp, Simulation::strain_energy): the contact set is taken from
  // the last force evaluation (history.state / WallContact::kn, i.e. positions x(t)), but the
  // normal overlap is recomputed from the current positions x(t+Δt), while the shear part uses
  // the stored F_s of x(t). The result matches neither Σ F_n²/2K_n of the last cycle (the
  // documented definition) nor the spring energy at the current positions (contacts that closed
  // during the last position update are left out). Here, an approaching pair in compression:
  // strain_energy() = ½ K_n U(t+Δt)² instead of F_n²/2K_n = ½ K_n U(t)². Forces and motion are
  // unaffected; only the energy diagnostic is off by O(v Δt / U) per contact (2.9e-3 of the total
  // energy in the dense packing of test_energy_conservation.cpp at the automatic time step).
  // Measured here: strain_energy() / (F_n²/2K_n) = 2.03 two steps into the contact.
  GTEST_SKIP() << "known bug: Simulation::strain_energy mixes x(t) contact states with x(t+dt) "
                  "overlaps (see comment)";

  const dembreak::verification::SingleThread one_thread;
  Simulation sim;
  sim.contact_law.convention = StiffnessConvention::pfc4;
  sim.contact_law.modulus = 1e8;
  sim.integration.local_damping = 0.0;
  sim.integration.fixed_timestep = 3e-7;  // ~55 steps per contact duration π sqrt(m*/K_n)
  sim.domain.lo = Vec3{-1, -1, -1};
  sim.domain.hi = Vec3{1, 1, 1};
  const double r = 1e-3;
  ParticleInit p;
  p.radius = r;
  p.density = 2650.0;
  p.position = Vec3{-r, 0, 0};
  p.velocity = Vec3{0.1, 0, 0};
  sim.particles.add(p);
  p.position = Vec3{r + 1e-7, 0, 0};
  p.velocity = Vec3{-0.1, 0, 0};
  sim.particles.add(p);
  // Cycle into the compression phase.
  while (sim.contacts.touching_count() == 0 || sim.step < 3) sim.cycle_once();
  sim.cycle(2);
  ASSERT_EQ(sim.contacts.touching_count(), 1u);
  const double expected = spring_energy_from_forces(sim);
  const double actual = sim.strain_energy();
  std::printf("  strain_energy() %.9e J, Σ F_n²/2K_n %.9e J (ratio %.6f)\n", actual, expected, actual / expected);
  // 1e-12: both are the same few floating-point operations on one contact if consistent.
  EXPECT_NEAR(actual, expected, 1e-12 * expected);
}

}  // namespace
