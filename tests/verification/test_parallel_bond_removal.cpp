// Deleting a bonded ball (docs/model.md §2.5, §5.4): the bonds of a deleted ball leave the model
// without being counted as broken bonds ("micro cracks"); the other bonds are unaffected.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "bond_helpers.h"
#include "engine/Simulation.h"
#include "specimen/BondInstaller.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using namespace dembreak::verification;

// Deleting a bonded ball removes its bonds (state removed, no crack event) and leaves the
// neighbour lists valid (an earlier version linked them to slot UINT32_MAX).
TEST(verificationParallelBondRemoval, DeletingABondedBallRemovesItsBonds) {
  const SingleThread one_thread;
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 7e9;
  sim.integration.local_damping = 0.0;
  sim.integration.fixed_timestep = 1e-8;
  sim.domain.lo = Vec3{-0.1, -0.1, -0.1};
  sim.domain.hi = Vec3{0.1, 0.1, 0.1};
  const double r = 1e-3, gap = 1e-9;
  ParticleInit p;
  p.radius = r;
  p.density = 2650.0;
  p.flags = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
  for (int i = 0; i < 3; ++i) {
    p.position = Vec3{i * (2.0 * r + gap), 0.0, 0.0};
    sim.particles.add(p);
  }
  BondSettings bs = constant_bond(20e9, 5.0, 1.0, 1e15, 1e15);
  bs.gap_tolerance = 2.0 * gap;
  Random rng(1);
  ASSERT_EQ(install_bonds(sim, bs, rng).installed, 2u);
  // Load bond (0,1) in tension, so that it visibly keeps working after the deletion.
  velocity_of(sim, 0) = Vec3{-1e-3, 0.0, 0.0};
  sim.cycle(10);
  std::vector<std::uint8_t> remove(sim.particles.size(), 0);
  remove[slot_of(sim, 2)] = 1;
  sim.remove_particles(remove);
  ASSERT_EQ(sim.particles.size(), 2u);
  sim.cycle(10);
  EXPECT_TRUE(sim.bonds.breaks.empty()) << "a deleted bond is not a broken bond";
  EXPECT_EQ(sim.bonds.intact_count(), 1u);
  for (const ParallelBond& b : sim.bonds.records()) {
    if (b.id_b == 2) {
      EXPECT_EQ(b.state, BondState::removed);
    } else {
      EXPECT_EQ(b.state, BondState::intact);
    }
  }
  ASSERT_EQ(sim.contacts.size(), 1u);
  EXPECT_GE(sim.contacts.bond[0], 0);
  // The remaining bond carries −k̄_n Ā · 20 steps · 1e-11 m.
  const auto bc = BondConstants::of(r, r, 1.0, 20e9, 5.0);
  const ParallelBond& b01 = sim.bonds.bond(0).id_b == 1 ? sim.bonds.bond(0) : sim.bonds.bond(1);
  EXPECT_NEAR(b01.fn / (-bc.kn * bc.area * 20 * 1e-11), 1.0, 1e-9);
}

}  // namespace
