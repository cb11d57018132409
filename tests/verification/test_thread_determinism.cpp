// The engine's reductions and force gathering are written to be independent of the thread count
// (fixed-order sums, no atomics). Two copies of one dense frictional, damped packing, cycled on
// one and on two OpenMP threads, must stay bit-identical. This also runs the parallel code paths
// that the other verification tests (run single-threaded for speed) do not.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <omp.h>

#include <cstdio>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "specimen/RandomPacking.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;

void run_pair(bool periodic) {
  Simulation sim;
  {
    const dembreak::verification::SingleThread one_thread;
    const double len = 13e-3;
    sim.contact_law.linear.convention = StiffnessConvention::pfc4;
    sim.contact_law.linear.modulus = 1e8;
    sim.integration.local_damping = 0.3;
    sim.domain.lo = Vec3{0, 0, 0};
    sim.domain.hi = Vec3{len, len, len};
    if (periodic) {
      sim.domain.periodic = {true, true, true};
    } else {
      dembreak::verification::add_box_walls(sim, sim.domain.lo, sim.domain.hi, 0.2);
    }
    Random rng(31);
    PackSettings ps;
    ps.lo = sim.domain.lo;
    ps.hi = sim.domain.hi;
    ps.radius_min = 0.4e-3;
    ps.radius_max = 1.3e-3;
    ps.radius_scale = 0.5;
    ps.count = 500;
    ps.friction = 0.5;
    pack_random(sim, ps, rng);
    expand_radii(sim, 1.9, 600, 6);
    for (std::size_t i = 0; i < sim.particles.size(); ++i)
      sim.particles.angular_velocity[i] = Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)} * 50.0;
    sim.neighbor.sort_interval = 100;
  }
  Simulation other = sim;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  sim.cycle(300);
  omp_set_num_threads(2);
  other.cycle(300);
  omp_set_num_threads(saved);

  ASSERT_EQ(sim.particles.size(), other.particles.size());
  EXPECT_EQ(sim.particles.id, other.particles.id);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    differing += !(sim.particles.position[i] == other.particles.position[i]) ||
                 !(sim.particles.velocity[i] == other.particles.velocity[i]) ||
                 !(sim.particles.angular_velocity[i] == other.particles.angular_velocity[i]) ||
                 !(sim.particles.force[i] == other.particles.force[i]);
  }
  std::printf("  %zu balls, %zu touching contacts, %llu rebuilds: %zu balls differ between 1 and 2 threads\n",
              sim.particles.size(), sim.touching_contacts(), static_cast<unsigned long long>(sim.counters.rebuilds),
              differing);
  // Exact: the claim is bit-for-bit reproducibility, so any difference is a race or an
  // order-dependent sum.
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(sim.kinetic_energy(), other.kinetic_energy());
  EXPECT_GT(sim.touching_contacts(), 500u) << "packing is not dense";
}

TEST(verificationThreadDeterminism, WalledFrictionalPacking) { run_pair(false); }
TEST(verificationThreadDeterminism, PeriodicFrictionalPacking) { run_pair(true); }

}  // namespace
