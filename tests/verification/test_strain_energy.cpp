// Simulation::strain_energy() against its definition (Simulation.h): ½K_n U_n² of every pair
// overlapping at the current positions plus |F_s|²/2K_s of the stored shear forces.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/Simulation.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;

/// ½K_n U² over the pairs overlapping at the current positions (O(N²), independent of the
/// neighbour list), plus the stored shear springs.
double spring_energy_at_positions(const Simulation& sim) {
  double e = 0.0;
  const auto& r = sim.particles.radius;
  const auto& x = sim.particles.position;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double u = r[i] + r[j] - norm(x[j] - x[i]);
      if (u > 0.0) e += 0.5 * sim.contact_law.linear.pair(r[i], r[j], 1.0, 1.0).kn * u * u;
    }
  for (std::size_t c = 0; c < sim.contacts.size(); ++c) {
    const ContactStiffness k = sim.contact_law.linear.pair(r[sim.contacts.a[c]], r[sim.contacts.b[c]], 1.0, 1.0);
    e += 0.5 * norm2(sim.contacts.shear_force[c]) / k.ks;
  }
  return e;
}

TEST(verificationStrainEnergy, MatchesSpringsAtCurrentPositions) {
  // An approaching pair in compression, sampled between cycles: the energy must be that of the
  // current overlap (an earlier version mixed the x(t) contact set with x(t+Δt) overlaps).
  const dembreak::verification::SingleThread one_thread;
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 1e8;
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
  const double expected = spring_energy_at_positions(sim);
  const double actual = sim.strain_energy();
  std::printf("  strain_energy() %.9e J, ½ K_n U² %.9e J (ratio %.6f)\n", actual, expected, actual / expected);
  // 1e-12: both are the same few floating-point operations on one contact if consistent.
  EXPECT_NEAR(actual, expected, 1e-12 * expected);
}

}  // namespace
