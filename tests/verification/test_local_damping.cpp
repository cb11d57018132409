// Local non-viscous damping on a single oscillator (docs/model.md §3.2): a ball resting on a wall
// under gravity, displaced from equilibrium and released, stays in contact and oscillates on the
// linear spring. F_d = −α |F| sign(v) scales the restoring force by (1 − α) while the ball moves
// toward equilibrium (F and v of the same sign) and by (1 + α) while it moves away. Energy
// balance over a quarter cycle: (1 − α) K A_k² / 2 = m v_max² / 2 = (1 + α) K A_{k+1}² / 2, so
// successive extremes satisfy |A_{k+1}| / |A_k| = sqrt((1 − α) / (1 + α)) per half cycle.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "engine/Simulation.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using dembreak::verification::ball_mass;

void run_damped_oscillator(double alpha, StiffnessConvention convention) {
  const dembreak::verification::SingleThread one_thread;
  const double r = 1e-3, rho = 2650.0, g = 9.81;
  Simulation sim;
  sim.contact_law.linear.convention = convention;
  sim.contact_law.linear.modulus = 1e8;
  sim.contact_law.linear.kn = 1e3;
  sim.contact_law.linear.ks = 2e2;
  sim.integration.local_damping = alpha;
  sim.integration.gravity = Vec3{0, 0, -g};
  sim.domain.lo = Vec3{-1, -1, -1};
  sim.domain.hi = Vec3{1, 1, 1};
  sim.walls.emplace_back("floor", Vec3{0, 0, 0}, Vec3{0, 0, 1});

  const double m = ball_mass(r, rho);
  const double kn = sim.contact_law.linear.wall(r, 1.0).kn;
  const double u_static = m * g / kn;
  const double z_eq = r - u_static;
  const double period = 2.0 * std::numbers::pi * std::sqrt(m / kn);
  sim.integration.fixed_timestep = period / 400.0;

  // Released from rest half a static overlap above equilibrium: the overlap stays in
  // (0.5, 1.5) U_static, so the contact never opens and the spring stays linear.
  ParticleInit p;
  p.position = Vec3{0, 0, z_eq + 0.5 * u_static};
  p.radius = r;
  p.density = rho;
  sim.particles.add(p);

  // Extremes of y = z − z_eq: the sample of largest |y| between two sign changes of y.
  std::vector<double> extremes;
  double y_prev = 0.5 * u_static, best = y_prev;  // the release point is the first extreme
  const int half_cycles = 12;
  while (static_cast<int>(extremes.size()) <= half_cycles) {  // half_cycles + 1 extremes
    sim.cycle_once();
    ASSERT_GT(sim.walls[0].contacts.size(), 0u);
    ASSERT_GT(sim.walls[0].contacts[0].kn, 0.0) << "contact opened";
    const double y = sim.particles.position[0].z - z_eq;
    if ((y > 0.0) != (y_prev > 0.0)) {
      if (best != 0.0) extremes.push_back(best);
      best = 0.0;
    }
    if (std::abs(y) > std::abs(best)) best = y;
    y_prev = y;
    ASSERT_LT(sim.step, 100000u);
  }
  const double expected = std::sqrt((1.0 - alpha) / (1.0 + alpha));
  std::printf("  alpha %.2f: expected ratio %.6f; measured", alpha, expected);
  for (std::size_t k = 1; k < extremes.size(); ++k) {
    const double ratio = -extremes[k] / extremes[k - 1];  // extremes alternate in sign
    std::printf(" %.6f", ratio);
    // 2 %: with 400 steps per period the sampled extreme is within (ω dt)²/8 ≈ 3e-5 of the true
    // one, and the one-step lag of sign(v) at the turning points costs O(ω dt)² of the energy.
    EXPECT_NEAR(ratio / expected, 1.0, 0.02) << "half cycle " << k;
  }
  std::printf("\n");
  // The decay over all half cycles, a stronger check on any bias: same argument, per half cycle.
  const double total = std::abs(extremes.back() / extremes.front());
  EXPECT_NEAR(std::log(total) / std::log(expected), static_cast<double>(half_cycles), 0.02 * half_cycles);
}

TEST(verificationLocalDamping, Alpha01Constant) { run_damped_oscillator(0.1, StiffnessConvention::constant); }
TEST(verificationLocalDamping, Alpha02Constant) { run_damped_oscillator(0.2, StiffnessConvention::constant); }
TEST(verificationLocalDamping, Alpha07Pfc4) { run_damped_oscillator(0.7, StiffnessConvention::pfc4); }

}  // namespace
