// Placed balls (src/specimen/PlacedBalls.h): ids continuing the store's, masses and initial
// motion; the placement checks (overlap with the model's balls, with earlier balls of the list,
// across a periodic boundary, with the domain and the walls, touching allowed); the CSV reader's
// columns and errors; and the random packing (src/specimen/RandomPacking.h) beside the balls of
// earlier stages, which it must not overlap.
//
// Suite names start with "unit" so that `ctest -R unit` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "input_error.h"
#include "specimen/PlacedBalls.h"
#include "specimen/RandomPacking.h"

namespace {

using namespace dembreak;
using dembreak::testing::error_of;

Simulation empty_box(double side = 1e-2, bool walls = true) {
  Simulation sim;
  sim.domain.lo = Vec3{0.0, 0.0, 0.0};
  sim.domain.hi = Vec3{side, side, side};
  sim.contact_law.linear.modulus = 7e9;
  if (walls) sim.add_box_walls();
  return sim;
}

PlacedBall ball(Vec3 x, double r, std::string origin = "test") {
  PlacedBall b;
  b.position = x;
  b.radius = r;
  b.density = 2650.0;
  b.origin = std::move(origin);
  return b;
}

/// Smallest gap between any two balls of the model (negative: an overlap).
double smallest_gap(const Simulation& sim) {
  const auto& p = sim.particles;
  double gap = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.position[j] - p.position[i];
      sim.domain.minimum_image(d);
      gap = std::min(gap, norm(d) - p.radius[i] - p.radius[j]);
    }
  return gap;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("dembreak-test-" + name);
  std::ofstream(path) << text;
  return path;
}

TEST(unitPlacedBalls, IdsContinueTheStoreAndMotionIsAsGiven) {
  Simulation sim = empty_box();
  ParticleInit init;
  init.radius = 1e-3;
  init.density = 2650.0;
  for (int k = 0; k < 3; ++k) {
    init.position = Vec3{2e-3 + 3e-3 * k, 2e-3, 2e-3};
    sim.particles.add(init);
  }
  std::vector<PlacedBall> balls{ball({5e-3, 7e-3, 5e-3}, 0.5e-3), ball({5e-3, 5e-3, 7e-3}, 0.8e-3)};
  balls[0].velocity = Vec3{0.1, 0.0, -0.2};
  balls[1].spin = Vec3{0.0, 30.0, 0.0};
  balls[1].density = 1000.0;
  balls[1].friction = 0.4;
  ASSERT_FALSE(placement_fault(sim, balls, false).has_value());
  place_balls(sim, balls);
  const auto& p = sim.particles;
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p.id[3], 3u);
  EXPECT_EQ(p.id[4], 4u);
  EXPECT_EQ(p.next_id(), 5u);
  EXPECT_EQ(p.velocity[3], (Vec3{0.1, 0.0, -0.2}));
  EXPECT_EQ(p.angular_velocity[4], (Vec3{0.0, 30.0, 0.0}));
  EXPECT_EQ(p.friction[4], 0.4);
  EXPECT_EQ(p.flags[4], 0u);
  // m = ρ (4/3)π R³, I = (2/5) m R² (docs/model.md §3.1).
  const double m = 1000.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.8e-3, 3);
  EXPECT_NEAR(p.mass[4] / m, 1.0, 1e-15);
  EXPECT_NEAR(p.inertia[4] / (0.4 * m * 0.64e-6), 1.0, 1e-15);
  EXPECT_GT(sim.dt, 0.0) << "the time step is estimated again";
}

TEST(unitPlacedBalls, OverlapWithTheModelOrTheListIsRefusedNamingBoth) {
  Simulation sim = empty_box();
  ParticleInit init;
  init.radius = 1e-3;
  init.density = 2650.0;
  init.position = Vec3{5e-3, 5e-3, 5e-3};
  sim.particles.add(init);
  const std::vector<PlacedBall> into_model{ball({6.5e-3, 5e-3, 5e-3}, 1e-3, "stages.0.balls.0")};
  const auto fault = placement_fault(sim, into_model, false);
  ASSERT_TRUE(fault.has_value());
  EXPECT_CONTAINS(*fault, "ball 0 (stages.0.balls.0) at (0.0065, 0.005, 0.005) m, radius 0.001 m, overlaps ball id 0");
  EXPECT_CONTAINS(*fault, "by 0.0005 m");
  EXPECT_FALSE(placement_fault(sim, into_model, true).has_value()) << "allow_overlap";
  const std::vector<PlacedBall> each_other{ball({2e-3, 2e-3, 2e-3}, 1e-3, "balls.0"),
                                           ball({2e-3, 2e-3, 2.5e-3}, 0.4e-3, "balls.1")};
  const auto mutual = placement_fault(sim, each_other, false);
  ASSERT_TRUE(mutual.has_value());
  EXPECT_CONTAINS(*mutual, "ball 1 (balls.1)");
  EXPECT_CONTAINS(*mutual, "overlaps ball 0 of this stage (balls.0)");
}

TEST(unitPlacedBalls, TouchingBallsAndWallsFit) {
  // A row of touching balls at decimal coordinates, the first and last touching the walls: the
  // rounding of 0.1 + 0.2 k mm must not read as an overlap.
  Simulation sim = empty_box(2e-3);
  std::vector<PlacedBall> row;
  for (int k = 0; k < 10; ++k) row.push_back(ball({(0.1 + 0.2 * k) * 1e-3, 1e-3, 1e-3}, 0.1e-3));
  EXPECT_FALSE(placement_fault(sim, row, false).has_value()) << *placement_fault(sim, row, false);
  row.push_back(ball({1.0e-3, 1.05e-3, 1e-3}, 0.1e-3));
  EXPECT_TRUE(placement_fault(sim, row, false).has_value());
}

TEST(unitPlacedBalls, DomainAndWalls) {
  Simulation open = empty_box(1e-2, false);
  const std::vector<PlacedBall> outside{ball({5e-3, 11e-3, 5e-3}, 1e-3)};
  EXPECT_CONTAINS(*placement_fault(open, outside, false), "lies outside the domain along y [0, 0.01] m");
  EXPECT_CONTAINS(*placement_fault(open, outside, true), "lies outside the domain along y");
  const std::vector<PlacedBall> reaching{ball({5e-3, 9.5e-3, 5e-3}, 1e-3)};
  EXPECT_CONTAINS(*placement_fault(open, reaching, false), "reaches out of the domain along y");
  EXPECT_FALSE(placement_fault(open, reaching, true).has_value());

  Simulation walled = empty_box();
  walled.walls.push_back(Wall::cylinder("core", Vec3{5e-3, 5e-3, 0.0}, Vec3{0, 0, 1}, 2e-3, false));
  EXPECT_CONTAINS(*placement_fault(walled, reaching, false), "overlaps wall 'ymax' by 0.0005 m");
  EXPECT_FALSE(placement_fault(walled, reaching, true).has_value());
  const std::vector<PlacedBall> in_core{ball({5e-3, 6e-3, 5e-3}, 0.5e-3)};
  EXPECT_CONTAINS(*placement_fault(walled, in_core, true), "lies behind wall 'core'");
  const std::vector<PlacedBall> on_core{ball({5e-3, 7.4e-3, 5e-3}, 0.5e-3)};
  EXPECT_CONTAINS(*placement_fault(walled, on_core, false), "overlaps wall 'core' by 0.0001 m");
}

TEST(unitPlacedBalls, OverlapAcrossAPeriodicBoundary) {
  Simulation sim = empty_box(1e-2, false);
  sim.domain.periodic = {true, false, false};
  const std::vector<PlacedBall> across{ball({0.2e-3, 5e-3, 5e-3}, 0.5e-3), ball({9.7e-3, 5e-3, 5e-3}, 0.5e-3)};
  const auto fault = placement_fault(sim, across, false);
  ASSERT_TRUE(fault.has_value());
  EXPECT_CONTAINS(*fault, "overlaps ball 0 of this stage");
  EXPECT_CONTAINS(*placement_fault(sim, std::vector<PlacedBall>{ball({10e-3, 5e-3, 5e-3}, 0.5e-3)}, false),
                  "outside the periodic cell along x");
}

TEST(unitPlacedBalls, CsvColumnsAndErrors) {
  const auto good = write_file("balls-good.csv",
                               "x, y, z, radius, wx, wy, wz\n0.001,0.002,0.003,5e-4,0,0,10\n\n"
                               "0.004,0.002,0.003,5e-4,1,2,3\n");
  const auto balls = read_placed_balls(good, 2000.0, 0.3);
  ASSERT_EQ(balls.size(), 2u);
  EXPECT_EQ(balls[1].position, (Vec3{0.004, 0.002, 0.003}));
  EXPECT_EQ(balls[1].spin, (Vec3{1, 2, 3}));
  EXPECT_EQ(balls[0].velocity, (Vec3{}));
  EXPECT_EQ(balls[0].density, 2000.0);
  EXPECT_EQ(balls[0].friction, 0.3);
  EXPECT_CONTAINS(balls[1].origin, "line 4 of");
  const std::vector<std::pair<std::string, std::string>> bad{
      {"x,y,z\n1,2,3\n", "has no column 'radius'"},
      {"x,y,z,radius,colour\n", "column 'colour' is unknown"},
      {"x,y,z,radius,x\n", "column 'x' is repeated"},
      {"x,y,z,radius,vx,vy\n", "give all of vx,vy,vz or none"},
      {"x,y,z,radius\n0.001,0.002,abc,1e-3\n", ":2: 'abc' is not a finite number"},
      {"x,y,z,radius\n0.001,0.002,0.003,-1e-3\n", ":2: radius -0.001 m must be positive"},
      {"x,y,z,radius\n0.001,0.002,0.003\n", ":2: 3 values, the header names 4 columns"},
      {"x,y,z,radius\n0.001,0.002,0.003,1e-40\n", "outside the magnitudes"},
      {"x,y,z,radius\n", "no balls below the header"},
  };
  for (const auto& [text, message] : bad) {
    const auto path = write_file("balls-bad.csv", text);
    EXPECT_CONTAINS(error_of([&] { (void)read_placed_balls(path, 2650.0, 0.0); }), message);
  }
  EXPECT_CONTAINS(error_of([] { (void)read_placed_balls("/nonexistent/balls.csv", 2650.0, 0.0); }), "cannot open it");
}

TEST(unitPlacedBalls, PackBesideEarlierBallsDoesNotOverlapThem) {
  // A second pack into a region that covers the first one's and reaches past it, and a pack
  // around a large placed ball: no ball overlaps another.
  Simulation sim = empty_box();
  Random rng(11);
  PackSettings first;
  first.lo = Vec3{0.0, 0.0, 0.0};
  first.hi = Vec3{6e-3, 1e-2, 1e-2};
  first.radius_min = 0.3e-3;
  first.radius_max = 0.5e-3;
  first.target_porosity = 0.75;
  const std::size_t n1 = pack_random(sim, first, rng);
  ASSERT_GT(n1, 100u);
  PackSettings second = first;
  second.lo = Vec3{3e-3, 0.0, 0.0};
  second.hi = Vec3{1e-2, 1e-2, 1e-2};
  second.radius_min = 0.2e-3;
  second.radius_max = 0.9e-3;  // larger than the first pack's: the cells must take both
  second.target_porosity = 0.9;
  const std::size_t n2 = pack_random(sim, second, rng);
  ASSERT_GT(n2, 10u);
  EXPECT_EQ(sim.particles.size(), n1 + n2);
  EXPECT_GE(smallest_gap(sim), 0.0);

  Simulation around = empty_box();
  const std::vector<PlacedBall> big{ball({5e-3, 5e-3, 5e-3}, 3e-3)};
  place_balls(around, big);
  Random rng2(5);
  PackSettings fill;
  fill.lo = Vec3{0.0, 0.0, 0.0};
  fill.hi = Vec3{1e-2, 1e-2, 1e-2};
  fill.radius_min = 0.2e-3;
  fill.radius_max = 0.3e-3;
  fill.target_porosity = 0.8;
  ASSERT_GT(pack_random(around, fill, rng2), 100u);
  EXPECT_GE(smallest_gap(around), 0.0);

  // A region the earlier ball fills: the message says why.
  PackSettings inside = fill;
  inside.lo = Vec3{4e-3, 4e-3, 4e-3};
  inside.hi = Vec3{6e-3, 6e-3, 6e-3};
  inside.count = 1;
  inside.max_attempts = 100;
  EXPECT_CONTAINS(error_of([&] { (void)pack_random(around, inside, rng2); }),
                  "beside the 1 balls of earlier stages in or next to the region");
}

}  // namespace
