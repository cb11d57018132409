// Specimen measures of genesis (docs/model.md §4.3, §5.1): porosity of a regular packing, wall
// stress as the sum of wall contact forces over the current area, floater removal.
#include <gtest/gtest.h>

#include <cmath>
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
  sim.contact_law.linear.modulus = 7e9;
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

TEST(verificationSpecimenMetrics, InteriorPorosityCutsTheSpheresAtTheInsetBox) {
  // 6³ balls of R = 1 mm in a 12 mm cube. Inset by R, the box [1, 11]³ mm cuts the outer
  // layer's balls through their centres: each face ball keeps half its volume, each edge ball a
  // quarter, each corner ball an eighth, the 4³ inner balls all of it. Solid volume = (4³ + 6·4²/2 +
  // 12·4/4 + 8/8) × (4/3)πR³ = 125 × (4/3)πR³ = (4/3)π (5R)³ over a (10R)³ box: 1 − π/6 again.
  const double r = 1e-3;
  const Simulation sim = simple_cubic(6, r);
  EXPECT_NEAR(interior_porosity(sim, r, 1e-5), 1.0 - std::numbers::pi / 6.0, 2e-4);
  // Inset by 2R the box [2, 10]³ mm holds the 4³ inner balls whole: 64 (4/3)πR³ / (8R)³ = π/6.
  EXPECT_NEAR(interior_porosity(sim, 2.0 * r, 1e-5), 1.0 - std::numbers::pi / 6.0, 2e-4);
  // A cut off-centre, against the exact spherical cap: one ball whose centre lies 0.5 mm above
  // the inset box's lower face.
  Simulation one;
  one.contact_law.linear.modulus = 7e9;
  one.domain.hi = {0.01, 0.01, 0.01};
  one.add_box_walls();
  ParticleInit b;
  b.radius = r;
  b.density = 2650;
  b.position = {0.005, 0.005, 0.0015};  // the z-plane of a 1 mm inset cuts it 0.5 mm below its centre
  one.particles.add(b);
  // Cap below z = 1 mm has height h = 0.5 mm: V_cap = π h² (3R − h)/3.
  const double h = 0.5e-3;
  const double kept = (4.0 / 3.0) * std::numbers::pi * r * r * r - std::numbers::pi * h * h * (3.0 * r - h) / 3.0;
  const double box = 8e-3 * 8e-3 * 8e-3;
  EXPECT_NEAR(1.0 - interior_porosity(one, 1e-3, 1e-5), kept / box, 2e-4 * kept / box);
  EXPECT_TRUE(std::isnan(interior_porosity(one, 6e-3)));  // no volume left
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
  EXPECT_NEAR(fn, 25.0 * sim.contact_law.linear.wall(1e-3, 1.0).kn * 1e-6, 1e-9 * fn);
}

TEST(verificationSpecimenMetrics, FloaterRemovalLeavesNoBallWithFewerThanThreeContacts) {
  Simulation sim;
  sim.contact_law.linear.modulus = 7e9;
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
