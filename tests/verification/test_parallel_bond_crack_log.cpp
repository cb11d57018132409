// Determinism of the crack log (docs/model.md §2.5): a small bonded packing (random insertion,
// radius expansion, 30 % of the contacts bonded with low, scattered strengths and U(0, 1] radius
// multipliers) is compressed by a moving wall until many bonds break. Two runs built from the
// same seed must log identical events — same step, ids, mode, stresses and position — in the
// same order (within a step the log is sorted by the pair's ids). Each event must also be
// consistent with its bond: the mode's stress reached the bond's strength, and the bond is
// broken in that mode.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include "bond_helpers.h"
#include "core/Random.h"
#include "engine/Simulation.h"
#include "specimen/BondInstaller.h"
#include "specimen/RandomPacking.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using namespace dembreak::verification;

struct CrackRun {
  std::vector<BondBreak> breaks;
  std::vector<ParallelBond> bonds;
  std::size_t installed = 0, eligible = 0;
  std::vector<Vec3> position;
};

CrackRun run_crack(std::uint64_t seed) {
  const SingleThread one_thread;
  const double len = 8e-3;
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 7e9;
  sim.integration.local_damping = 0.7;
  sim.domain.lo = Vec3{0, 0, 0};
  sim.domain.hi = Vec3{len, len, len};
  add_box_walls(sim, sim.domain.lo, sim.domain.hi, 0.0);
  Random rng(seed);
  PackSettings ps;
  ps.lo = sim.domain.lo;
  ps.hi = sim.domain.hi;
  ps.radius_min = 0.5e-3;
  ps.radius_max = 0.8e-3;
  ps.radius_scale = 0.5;
  ps.count = 260;  // full-size solid fraction 0.6: jammed by the walls after expansion
  ps.friction = 0.0;
  pack_random(sim, ps, rng);
  expand_radii(sim, 2.0, 2000, 20);
  sim.cycle(2000);
  BondSettings bs;
  bs.fraction = 0.3;
  bs.cement_modulus = 20e9;
  bs.kn_over_ks = 5.0;
  bs.friction_angle_deg = 20.0;
  bs.tensile_strength = Distribution{Distribution::Kind::normal, 3e6, 1e6};
  bs.cohesion = Distribution{Distribution::Kind::weibull, 5e6, 3.0};
  bs.radius_multiplier = Distribution{Distribution::Kind::uniform, 0.0, 1.0};
  const BondInstallReport rep = install_bonds(sim, bs, rng);
  sim.refresh_neighbors();  // link the bonds before the Δt estimate (see test_parallel_bond_timestep.cpp)
  sim.update_time_step();
  for (auto& mu : sim.particles.friction) mu = 0.5;
  // Compress along z: the top wall moves down at 0.5 m/s.
  sim.walls[sim.wall_index("zhi")].velocity = 0.5;
  sim.cycle(3000);
  CrackRun out;
  out.breaks = sim.bonds.breaks;
  out.bonds = sim.bonds.records();
  out.installed = rep.installed;
  out.eligible = rep.eligible;
  out.position = sim.particles.position;
  return out;
}

TEST(verificationParallelBondCrackLog, IdenticalAcrossRuns) {
  const CrackRun a = run_crack(41), b = run_crack(41);
  const auto [tension, shear] = [&] {
    std::size_t t = 0, s = 0;
    for (const auto& e : a.breaks) (e.mode == BondState::broken_tension ? t : s) += 1;
    return std::pair{t, s};
  }();
  std::printf("  %zu of %zu eligible contacts bonded; %zu bonds broke (%zu tension, %zu shear), first at step %llu, "
              "last at step %llu\n",
              a.installed, a.eligible, a.breaks.size(), tension, shear,
              a.breaks.empty() ? 0ull : static_cast<unsigned long long>(a.breaks.front().step),
              a.breaks.empty() ? 0ull : static_cast<unsigned long long>(a.breaks.back().step));
  ASSERT_GT(a.installed, 50u);
  EXPECT_NEAR(static_cast<double>(a.installed), 0.3 * static_cast<double>(a.eligible), 0.5 + 1e-9);
  ASSERT_GT(a.breaks.size(), 10u) << "the loading should break many bonds";
  EXPECT_LT(a.breaks.size(), a.installed) << "some bonds should survive";
  EXPECT_GT(tension, 0u);
  EXPECT_GT(shear, 0u);
  ASSERT_EQ(a.breaks.size(), b.breaks.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < a.breaks.size(); ++k) {
    const BondBreak &x = a.breaks[k], &y = b.breaks[k];
    const bool same = x.step == y.step && x.id_a == y.id_a && x.id_b == y.id_b && x.mode == y.mode &&
                      x.sigma_max == y.sigma_max && x.tau_max == y.tau_max && x.point == y.point &&
                      x.radius_multiplier == y.radius_multiplier && x.time == y.time;
    differing += same ? 0 : 1;
  }
  // Exact: the claim is bit-for-bit reproducibility.
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(a.position.size(), b.position.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < std::min(a.position.size(), b.position.size()); ++i)
    moved += a.position[i] == b.position[i] ? 0 : 1;
  EXPECT_EQ(moved, 0u);

  // Order: steps non-decreasing, and within a step by pair key; every pair breaks at most once.
  std::vector<std::uint64_t> keys;
  for (std::size_t k = 0; k < a.breaks.size(); ++k) {
    const BondBreak& e = a.breaks[k];
    EXPECT_LT(e.id_a, e.id_b);
    keys.push_back(pair_key(e.id_a, e.id_b));
    if (k == 0) continue;
    const BondBreak& p = a.breaks[k - 1];
    EXPECT_LE(p.step, e.step);
    if (p.step == e.step) {
      EXPECT_LT(pair_key(p.id_a, p.id_b), pair_key(e.id_a, e.id_b));
    }
  }
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(std::adjacent_find(keys.begin(), keys.end()), keys.end()) << "a bond broke twice";

  // Each event against its bond: state, and the failure criterion of docs/model.md §2.4.
  std::size_t broken_states = 0;
  for (const ParallelBond& bd : a.bonds)
    broken_states += (bd.state == BondState::broken_tension || bd.state == BondState::broken_shear) ? 1 : 0;
  EXPECT_EQ(broken_states, a.breaks.size());
  for (const BondBreak& e : a.breaks) {
    const ParallelBond* bond = nullptr;
    for (const ParallelBond& bd : a.bonds)
      if (bd.id_a == e.id_a && bd.id_b == e.id_b) bond = &bd;
    ASSERT_NE(bond, nullptr);
    EXPECT_EQ(bond->state, e.mode);
    EXPECT_EQ(bond->radius_multiplier, e.radius_multiplier);
    if (e.mode == BondState::broken_tension) {
      EXPECT_GE(e.sigma_max, bond->tensile_strength);
    } else {
      EXPECT_LT(e.sigma_max, bond->tensile_strength);
      // τ̄_max ≥ c̄ − σ̄ tan φ̄ ≥ c̄ − σ̄_c tan φ̄ (σ̄ is capped at σ̄_c; the failing σ̄ itself is not
      // logged, and the broken bond's stored state need not be kept).
      EXPECT_GE(e.tau_max, bond->cohesion - bond->tensile_strength * bond->tan_friction);
    }
  }
}

// Not vacuous: another seed gives another specimen and another log.
TEST(verificationParallelBondCrackLog, DependsOnSeed) {
  const CrackRun a = run_crack(41), b = run_crack(42);
  bool same = a.breaks.size() == b.breaks.size();
  for (std::size_t k = 0; same && k < a.breaks.size(); ++k)
    same = a.breaks[k].step == b.breaks[k].step && a.breaks[k].id_a == b.breaks[k].id_a &&
           a.breaks[k].id_b == b.breaks[k].id_b && a.breaks[k].mode == b.breaks[k].mode;
  EXPECT_FALSE(same);
}

}  // namespace
