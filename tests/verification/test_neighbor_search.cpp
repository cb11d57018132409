// Neighbour search and Verlet list against an O(N²) reference: polydisperse packings with a
// radius ratio ≥ 3.25, walled and fully periodic, with random motion and many list rebuilds.
// At every force evaluation, every pair with |d| < R_i + R_j must be a stored candidate and be
// flagged touching (and no other pair may be), and the cell search must equal brute force exactly.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "neighbor/NeighborGrid.h"
#include "specimen/RandomPacking.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;

/// A set of slot pairs as a sorted vector of keys (lower slot first).
using PairSet = std::vector<std::uint64_t>;

std::uint64_t key(std::uint32_t i, std::uint32_t j) {
  return (static_cast<std::uint64_t>(std::min(i, j)) << 32) | std::max(i, j);
}

PairSet as_set(const std::vector<SlotPair>& v) {
  PairSet s;
  s.reserve(v.size());
  for (auto [i, j] : v) s.push_back(key(i, j));
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

bool contains(const PairSet& s, std::uint64_t k) { return std::binary_search(s.begin(), s.end(), k); }

struct Case {
  double r_min, r_max;
  bool periodic;
  std::uint64_t seed;
};

void run_case(const Case& c) {
  // A few hundred balls: one thread is as fast, and immune to a loaded machine's barriers.
  const dembreak::verification::SingleThread one_thread;
  const double len = 14e-3;  // periodic: ≥ 3 (2 R_max + skin) = 8.4 mm
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 1e8;
  sim.integration.local_damping = 0.0;
  sim.domain.lo = Vec3{0, 0, 0};
  sim.domain.hi = Vec3{len, len, len};
  if (c.periodic) {
    sim.domain.periodic = {true, true, true};
  } else {
    dembreak::verification::add_box_walls(sim, sim.domain.lo, sim.domain.hi, 0.3);
  }
  Random rng(c.seed);
  PackSettings ps;
  ps.lo = sim.domain.lo;
  ps.hi = sim.domain.hi;
  ps.radius_min = c.r_min;
  ps.radius_max = c.r_max;
  ps.target_porosity = 0.60;
  ps.friction = 0.3;
  const std::size_t n = pack_random(sim, ps, rng);
  ASSERT_GT(n, 100u);

  // Random velocities: about 2 % of R_min per step, so the list is rebuilt every few steps and
  // collisions compress contacts to a few percent of R_min.
  sim.update_time_step();
  const double speed = 0.02 * c.r_min / sim.dt;
  for (std::size_t i = 0; i < n; ++i) {
    sim.particles.velocity[i] = Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)} * speed;
    sim.particles.angular_velocity[i] = Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)} *
                                        (speed / c.r_min);
  }
  sim.neighbor.sort_interval = 200;  // exercise re-sorting of the slots too

  const int steps = 1200;
  std::size_t checked_touching = 0, max_touching = 0;
  std::unordered_map<std::uint64_t, Vec3> pos_by_id;
  std::vector<Vec3> x_prev(n);
  for (int step = 0; step < steps; ++step) {
    // Positions at which this cycle evaluates the forces (slots may be re-sorted and periodic
    // coordinates wrapped by a rebuild inside the cycle, so keep them by id).
    pos_by_id.clear();
    for (std::size_t s = 0; s < n; ++s) pos_by_id[sim.particles.id[s]] = sim.particles.position[s];
    sim.cycle_once();
    for (std::size_t s = 0; s < n; ++s) x_prev[s] = pos_by_id.at(sim.particles.id[s]);

    PairSet candidates, touching_flagged;
    for (std::size_t k = 0; k < sim.contacts.size(); ++k) {
      const std::uint64_t pk = key(sim.contacts.a[k], sim.contacts.b[k]);
      candidates.push_back(pk);
      if (sim.contacts.state[k] & bits(ContactState::touching)) touching_flagged.push_back(pk);
    }
    std::sort(candidates.begin(), candidates.end());
    std::sort(touching_flagged.begin(), touching_flagged.end());
    ASSERT_TRUE(std::adjacent_find(candidates.begin(), candidates.end()) == candidates.end())
        << "duplicate candidate pair at step " << sim.step;
    // Touching pairs by brute force (minimum image on periodic axes).
    const PairSet touching = as_set(brute_force_pairs(x_prev, sim.particles.radius, sim.domain, 0.0));
    for (std::uint64_t pk : touching) {
      ASSERT_TRUE(contains(candidates, pk)) << "touching pair (" << (pk >> 32) << ", " << (pk & 0xffffffffu)
                                            << ") missing from the candidate list at step " << sim.step;
    }
    // Touching flag ⇔ overlap. Exact equality can fail only for a pair within rounding of
    // |d| = R_i + R_j; none occurs with these seeds, and such a tie would show up as a mismatch.
    ASSERT_EQ(touching_flagged, touching) << "touching flags differ from the overlaps at step " << sim.step;
    checked_touching += touching.size();
    max_touching = std::max(max_touching, touching.size());

    // Ball–wall contacts: every ball overlapping a wall is a touching wall contact.
    for (const auto& wall : sim.walls) {
      std::vector<std::uint8_t> wall_touching(n, 0);
      for (const auto& wc : wall.contacts)
        if (wc.kn > 0.0) ++wall_touching[wc.slot];
      for (std::uint32_t s = 0; s < n; ++s) {
        const bool overlaps = sim.particles.radius[s] - wall.distance(x_prev[s]) > 0.0;
        ASSERT_EQ(overlaps ? 1 : 0, wall_touching[s]) << "wall " << wall.name << " ball " << s;
      }
    }

    // Cell search == brute force as sets, for the automatic skin, no skin and a large skin
    // (R_max: the largest the 14 mm periodic cell allows, 3 (2 R_max + skin) ≤ L).
    if (step % 100 == 0) {
      for (double skin : {sim.skin(), 0.0, c.r_max}) {
        const auto cells = find_candidate_pairs(sim.particles.position, sim.particles.radius, sim.domain, skin);
        const auto brute = brute_force_pairs(sim.particles.position, sim.particles.radius, sim.domain, skin);
        EXPECT_EQ(cells.size(), as_set(cells).size()) << "duplicates from the cell search";
        EXPECT_GT(brute.size(), 0u);
        ASSERT_EQ(as_set(cells), as_set(brute)) << "skin " << skin << " at step " << sim.step;
      }
    }
  }
  std::printf("  %zu balls, R %.2f-%.2f mm, %s: %d steps, %llu rebuilds, %llu sorts, %zu touching pairs checked "
              "(max %zu at once)\n",
              n, c.r_min * 1e3, c.r_max * 1e3, c.periodic ? "periodic" : "walled", steps,
              static_cast<unsigned long long>(sim.counters.rebuilds),
              static_cast<unsigned long long>(sim.counters.sorts), checked_touching, max_touching);
  EXPECT_GT(sim.counters.rebuilds, 20u) << "motion too slow to exercise the Verlet list";
  EXPECT_GT(max_touching, 10u) << "too few contacts to be a test";
}

// Radius growth between cycles (expand_radii, the expand stage): two resting balls just outside
// each other's Verlet cut-off are grown into a 0.09 mm overlap in one increment. The very next
// force evaluation must see the contact, F_n = K_n U_n (closed form, pfc4: 2 E_c R).
//
// (An earlier version saw growth made between cycles only one cycle late.)
void run_growth(bool through_expand_radii) {
  const dembreak::verification::SingleThread one_thread;
  const double r = 1e-3, gap = 0.51e-3;  // auto skin 0.5 R = 0.5 mm: not a candidate pair
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 1e8;
  sim.domain.lo = Vec3{-1, -1, -1};
  sim.domain.hi = Vec3{1, 1, 1};
  ParticleInit p;
  p.radius = r;
  p.density = 2650.0;
  p.position = Vec3{-(r + 0.5 * gap), 0, 0};
  sim.particles.add(p);
  p.position = Vec3{r + 0.5 * gap, 0, 0};
  sim.particles.add(p);
  sim.cycle(3);
  ASSERT_EQ(sim.contacts.size(), 0u) << "set-up: the pair should be outside the Verlet cut-off";
  const double factor = 1.3;  // R: 1 → 1.3 mm, overlap 2 × 0.3 − 0.51 = 0.09 mm
  if (through_expand_radii) {
    expand_radii(sim, factor, 1, 1);  // one increment, one cycle
  } else {
    scale_radii(sim, factor);
    sim.cycle_once();
  }
  const double r1 = factor * r, u = 2.0 * r1 - (2.0 * r + gap);
  const double fn_expected = 2.0 * sim.contact_law.linear.modulus * r1 * u;
  const double fn = sim.contacts.size() == 1 ? norm(sim.contacts.force_on_b[0]) : 0.0;
  std::printf("  after growth: %zu candidate pairs, F_n %.6e N (expected %.6e N)\n", sim.contacts.size(), fn,
              fn_expected);
  // 1e-9: one force evaluation at rest, rounding only.
  EXPECT_NEAR(fn, fn_expected, 1e-9 * fn_expected) << "grown contact missed by the stale Verlet list";
}

TEST(verificationNeighborSearch, RadiusGrowthSeenByNextCycleScaleRadii) { run_growth(false); }
TEST(verificationNeighborSearch, RadiusGrowthSeenByNextCycleExpandRadii) { run_growth(true); }

TEST(verificationNeighborSearch, WalledRatio325) { run_case({0.4e-3, 1.3e-3, false, 11}); }
TEST(verificationNeighborSearch, WalledRatio65) { run_case({0.2e-3, 1.3e-3, false, 12}); }
TEST(verificationNeighborSearch, PeriodicRatio325) { run_case({0.4e-3, 1.3e-3, true, 13}); }
TEST(verificationNeighborSearch, PeriodicRatio65) { run_case({0.2e-3, 1.3e-3, true, 14}); }

}  // namespace
