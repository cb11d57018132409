// Specimen measures of genesis (physics.md §4.3, §5.1): porosity of a regular packing, wall
// stress as the sum of wall contact forces over the current area, floater removal.
#include <gtest/gtest.h>

#include <numbers>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "specimen/RandomPacking.h"
#include "specimen/SpecimenMetrics.h"
#include "verification_helpers.h"

namespace dembreak {
namespace {

/// n³ balls of radius R on a simple cubic lattice of spacing 2R filling [0, 2nR]³, box walls
/// tangent to the outer balls.
Simulation simple_cubic(int n, double radius) {
  Simulation sim;
  sim.contact_law.modulus = 7e9;
  const double side = 2.0 * radius * n;
  sim.domain.hi = {side, side, side};
  sim.add_box_walls();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        ParticleInit p;
        p.position = {radius * (2 * i + 1), radius * (2 * j + 1), radius * (2 * k + 1)};
        p.radius = radius;
        p.density = 2650;
        sim.particles.add(p);
      }
  return sim;
}

TEST(verificationSpecimenMetrics, SimpleCubicPorosityIsOneMinusPiOverSix) {
  const Simulation sim = simple_cubic(6, 1e-3);
  EXPECT_NEAR(specimen_porosity(sim), 1.0 - std::numbers::pi / 6.0, 1e-14);
}

TEST(verificationSpecimenMetrics, WallStressIsTheSumOfContactForcesOverTheCurrentArea) {
  verification::SingleThread one;
  Simulation sim = simple_cubic(5, 1e-3);
  // Push the xmax wall in by 1 µm and the ymax wall by 0.5 µm.
  sim.walls[sim.wall_index("xmax")].point.x -= 1e-6;
  sim.walls[sim.wall_index("ymax")].point.y -= 0.5e-6;
  sim.cycle_once();
  const std::size_t xmax = sim.wall_index("xmax");
  double fn = 0.0;
  for (const auto& c : sim.walls[xmax].contacts) fn += c.fn;
  const double ly = sim.walls[sim.wall_index("ymax")].point.y - sim.walls[sim.wall_index("ymin")].point.y;
  const double lz = sim.walls[sim.wall_index("zmax")].point.z - sim.walls[sim.wall_index("zmin")].point.z;
  EXPECT_EQ(sim.walls[xmax].touching, 25u);
  EXPECT_DOUBLE_EQ(sim.wall_stress(xmax), fn / (ly * lz));
  // Each of the 25 balls in the wall's layer carries K_n × 1 µm.
  EXPECT_NEAR(fn, 25.0 * sim.contact_law.wall(1e-3, 1.0).kn * 1e-6, 1e-9 * fn);
}

TEST(verificationSpecimenMetrics, FloaterRemovalLeavesNoBallWithFewerThanThreeContacts) {
  Simulation sim;
  sim.contact_law.modulus = 7e9;
  sim.domain.hi = {0.012, 0.012, 0.012};
  sim.add_box_walls();
  PackSettings ps;
  ps.lo = sim.domain.lo;
  ps.hi = sim.domain.hi;
  ps.radius_min = 0.3e-3;
  ps.radius_max = 0.9e-3;
  ps.radius_scale = 0.5;
  ps.target_porosity = 0.37;
  Random rng(3);
  pack_random(sim, ps, rng);
  expand_radii(sim, 2.0, 3000, 10);
  auto below = [&] {
    std::size_t n = 0;
    for (const auto c : contact_counts(sim)) n += c < 3;
    return n;
  };
  const std::size_t floaters = below();
  ASSERT_GT(floaters, 0u);  // the expanded packing has rattlers to remove
  const std::size_t before = sim.particles.size();
  const std::size_t removed = prune_floaters(sim, 3, true);
  EXPECT_GE(removed, floaters);
  EXPECT_EQ(sim.particles.size(), before - removed);
  EXPECT_EQ(below(), 0u);
}

}  // namespace
}  // namespace dembreak
