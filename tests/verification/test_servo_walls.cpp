// Servo-controlled walls (docs/model.md §4.4) and the cylindrical wall (§4.2), against their
// targets and closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "specimen/DensePacking.h"
#include "specimen/RandomPacking.h"
#include "verification_helpers.h"
#include "wall/Servo.h"

namespace dembreak {
namespace {

TEST(verificationServo, VelocityIsTheGainRuleWithItsCap) {
  ServoControl s;
  s.target = 1e6;
  s.relaxation = 0.5;
  const double area = 2e-3, k = 4e8, dt = 1e-7;
  // G = α A / (K Δt); v_out = G (σ − σ_req)
  const double gain = 0.5 * area / (k * dt);
  EXPECT_DOUBLE_EQ(servo_outward_velocity(s, 1.1e6, k, area, dt, 1e9), gain * 1e5);
  EXPECT_DOUBLE_EQ(servo_outward_velocity(s, 0.9e6, k, area, dt, 1e9), -gain * 1e5);
  EXPECT_DOUBLE_EQ(servo_outward_velocity(s, 5e6, k, area, dt, 0.25), 0.25);
  EXPECT_DOUBLE_EQ(servo_outward_velocity(s, 0.0, 0.0, area, dt, 0.25), -0.25);  // no contact: approach
}

TEST(verificationServo, RampIsLinearAndEndsAtTheTarget) {
  ServoControl s;
  s.start_ramp(2e5, 1.2e6, 10);
  for (int k = 1; k <= 10; ++k) EXPECT_NEAR(s.advance_ramp(), 2e5 + 1e5 * k, 1e-6);
  EXPECT_TRUE(s.ramp_finished());
  EXPECT_DOUBLE_EQ(s.advance_ramp(), 1.2e6);
}

/// Cycles until every servo wall is within `tol` of its target at a check (every 100 cycles)
/// with R_unb < 0.01, then holds for `hold` cycles and reports, for each half of the hold, the
/// largest relative miss of a wall's mean stress and the RMS relative deviation (the size of the
/// oscillation) over all servo walls.
struct HoldResult {
  bool reached = false;
  double last_miss = 0.0, last_ratio = 0.0;
  double mean_miss[2] = {0.0, 0.0};
  double rms[2] = {0.0, 0.0};
};
HoldResult servo_and_hold(Simulation& sim, double tol, std::uint64_t max_cycles, std::uint64_t hold) {
  HoldResult r;
  auto miss = [&] {
    double m = 0.0;
    for (std::size_t w = 0; w < sim.walls.size(); ++w)
      if (sim.walls[w].servo.active)
        m = std::max(m, std::abs(sim.wall_stress(w) / sim.walls[w].servo.ramp_end - 1.0));
    return m;
  };
  for (std::uint64_t c = 0; c < max_cycles; c += 100) {
    sim.cycle(100);
    r.last_miss = miss();
    r.last_ratio = sim.unbalanced_force_ratio();
    if (r.last_miss <= tol && r.last_ratio < 0.01) {
      r.reached = true;
      break;
    }
  }
  const std::size_t nw = sim.walls.size();
  for (int half = 0; half < 2; ++half) {
    std::vector<double> sum(nw, 0.0);
    double sq = 0.0;
    std::size_t samples = 0;
    for (std::uint64_t c = 0; c < hold / 2; ++c) {
      sim.cycle_once();
      for (std::size_t w = 0; w < nw; ++w) {
        if (!sim.walls[w].servo.active) continue;
        const double dev = sim.wall_stress(w) / sim.walls[w].servo.ramp_end - 1.0;
        sum[w] += dev;
        sq += dev * dev;
        ++samples;
      }
    }
    for (std::size_t w = 0; w < nw; ++w)
      r.mean_miss[half] = std::max(r.mean_miss[half], std::abs(sum[w] / static_cast<double>(hold / 2)));
    r.rms[half] = std::sqrt(sq / static_cast<double>(samples));
  }
  return r;
}

TEST(verificationServo, WallReachesAndHoldsItsTargetOnAnElasticPacking) {
  Simulation sim;
  build_dense_packing(sim, 1000, 7);
  const std::size_t top = sim.wall_index("zmax");
  sim.walls[top].servo.start_ramp(sim.wall_stress(top), 2e6, 2000);
  const HoldResult r = servo_and_hold(sim, 0.005, 60000, 4000);
  ASSERT_TRUE(r.reached) << "miss " << r.last_miss << ", R_unb " << r.last_ratio;
  EXPECT_LE(r.mean_miss[0], 0.005);
  EXPECT_LE(r.mean_miss[1], 0.005);
  // No growing oscillation: the later half fluctuates no more than the earlier one.
  EXPECT_LE(r.rms[1], 1.25 * r.rms[0] + 1e-4);
}

TEST(verificationServo, TrueTriaxialBoxReachesThreeDifferentTargets) {
  Simulation sim;
  build_dense_packing(sim, 1000, 8);
  // σH on x, σh on y, σv on z; σH/σh = 1.25 stays inside the strength of a μ = 0.5 packing
  // ((1 + sin φ)/(1 − sin φ) ≈ 2.5 for φ ≈ 25°), so the box can come to rest.
  const double target[3] = {2.5e6, 2.0e6, 2.25e6};
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    int axis = 0;
    for (int k = 0; k < 3; ++k)
      if (std::abs(sim.walls[w].normal[k]) > 0.5) axis = k;
    sim.walls[w].servo.start_ramp(sim.wall_stress(w), target[axis], 3000);
  }
  const HoldResult r = servo_and_hold(sim, 0.005, 40000, 2000);
  ASSERT_TRUE(r.reached) << "miss " << r.last_miss << ", R_unb " << r.last_ratio;
  EXPECT_LE(r.mean_miss[0], 0.005);
  EXPECT_LE(r.mean_miss[1], 0.005);
  EXPECT_LE(r.rms[1], 1.25 * r.rms[0] + 1e-4);
  const std::size_t x = sim.wall_index("xmax"), y = sim.wall_index("ymax"), z = sim.wall_index("zmax");
  EXPECT_GT(sim.wall_stress(x), sim.wall_stress(z));  // σH > σv > σh held apart
  EXPECT_GT(sim.wall_stress(z), sim.wall_stress(y));
}

TEST(verificationCylinderWall, ContactNormalAndForceOfOneBall) {
  verification::SingleThread one;
  Simulation sim;
  sim.contact_law.linear.modulus = 7e9;
  sim.domain.hi = {0.02, 0.02, 0.02};
  sim.walls.push_back(Wall::cylinder("cyl", {0.01, 0.01, 0.0}, {0, 0, 1}, 0.008));
  ParticleInit p;
  const double radius = 1e-3, overlap = 2e-6;
  // Centre at ρ = R_w − R + U_n along the direction (3, 4)/5 from the axis.
  const double rho = 0.008 - radius + overlap;
  p.position = {0.01 + 0.6 * rho, 0.01 + 0.8 * rho, 0.01};
  p.radius = radius;
  p.density = 2650;
  sim.particles.add(p);
  sim.cycle_once();
  const Wall& w = sim.walls[0];
  ASSERT_EQ(w.touching, 1u);
  const double kn = sim.contact_law.linear.wall(radius, 1.0).kn;
  EXPECT_NEAR(w.normal_force, kn * overlap, 1e-9 * kn * overlap);
  // The force on the ball points toward the axis: n = −e_ρ (docs/model.md §4.2).
  const Vec3 f = w.contacts[0].force_on_ball;
  EXPECT_NEAR(f.x / (kn * overlap), -0.6, 1e-12);
  EXPECT_NEAR(f.y / (kn * overlap), -0.8, 1e-12);
  EXPECT_NEAR(sim.wall_area(0), 2.0 * std::numbers::pi * 0.008 * 0.02, 1e-15);  // 2πR_w H, H = domain height
}

TEST(verificationCylinderWall, RadialServoReachesItsTargetWithFixedPlatens) {
  Simulation sim;
  sim.contact_law.linear.modulus = 7e9;
  sim.domain.hi = {0.01, 0.01, 0.004};
  sim.walls.push_back(Wall::cylinder("cylinder", {0.005, 0.005, 0.0}, {0, 0, 1}, 0.005));
  sim.walls.emplace_back("bottom", Vec3{0, 0, 0}, Vec3{0, 0, 1});
  sim.walls.emplace_back("top", Vec3{0, 0, 0.004}, Vec3{0, 0, -1});
  PackSettings ps;
  ps.lo = sim.domain.lo;
  ps.hi = sim.domain.hi;
  ps.cylinder = true;
  ps.axis_x = ps.axis_y = 0.005;
  ps.cylinder_radius = 0.005;
  ps.radius_min = 0.35e-3;
  ps.radius_max = 0.5e-3;
  ps.radius_scale = 0.5;
  ps.target_porosity = 0.38;
  ps.friction = 0.3;
  Random rng(5);
  pack_random(sim, ps, rng);
  expand_radii(sim, 2.0, 3000, 20);
  ASSERT_GT(sim.particles.size(), 300u);
  Wall& cyl = sim.walls[0];
  cyl.servo.start_ramp(sim.wall_stress(0), 1e6, 2000);
  const double platen_gap = sim.walls[2].point.z - sim.walls[1].point.z;
  // The unbonded frictional packing keeps creeping after the wall first meets the tolerance, and
  // how long depends on the packing, which the compiler's rounding changes (another -march, or
  // the sanitizer build, packs differently): the first 4000 cycles of the hold read a 0.23 % mean
  // miss in the Release build and 0.68 % under ASan+UBSan, the next 4000 0.26 % and 0.14 %. The
  // hold is therefore 8000 cycles and the mean over its second half is the steady state checked.
  const HoldResult r = servo_and_hold(sim, 0.005, 40000, 8000);
  ASSERT_TRUE(r.reached) << "miss " << r.last_miss << ", R_unb " << r.last_ratio;
  EXPECT_LE(r.mean_miss[1], 0.005);
  EXPECT_EQ(sim.walls[2].point.z - sim.walls[1].point.z, platen_gap);  // fixed platens: plane strain
  // The cylinder's stress is Σ F_n over 2π R_w H with H the platen separation (§4.3).
  double fn = 0.0;
  for (const auto& c : cyl.contacts) fn += c.fn;
  EXPECT_DOUBLE_EQ(sim.wall_stress(0), fn / (2.0 * std::numbers::pi * cyl.radius * platen_gap));
  // A platen's area is the cylinder's cross-section.
  EXPECT_DOUBLE_EQ(sim.wall_area(1), std::numbers::pi * cyl.radius * cyl.radius);
}


// R_unb over a subset (docs/model.md §5.5 restricted to the balls near a hole): a pressed free pair
// (each ball unbalanced by F, ratio 1) beside a line of three balls whose middle one is balanced
// between two equal overlaps (ratio 0). Equal radii and overlaps give every contact the same F,
// so each ratio is a count: whole 4F/5 over F, {middle} 0, {pair ball} 1, {end, middle} ½.
TEST(verificationUnbalancedRatio, SubsetRatioCountsOnlyItsBallsAndTheirContacts) {
  const double r = 1e-3, overlap = 1e-6;
  Simulation sim;
  sim.contact_law.linear.modulus = 1e9;
  sim.domain.lo = Vec3{-1e-2, -1e-2, -1e-2};
  sim.domain.hi = Vec3{1e-2, 1e-2, 1e-2};
  auto ball = [&](double x, double y) {
    ParticleInit b;
    b.position = Vec3{x, y, 0.0};
    b.radius = r;
    b.density = 2650.0;
    return b;
  };
  const double gap = 2 * r - overlap;
  sim.particles.add(ball(-5e-3, 4e-3));
  sim.particles.add(ball(-5e-3 + gap, 4e-3));
  for (int k = 0; k < 3; ++k) sim.particles.add(ball(-3e-3 + k * gap, -4e-3));
  sim.refresh_neighbors();
  sim.cycle_once();
  std::vector<std::uint8_t> region(sim.particles.size(), 0);
  auto ratio_of_ids = [&](std::initializer_list<std::uint64_t> ids) {
    std::fill(region.begin(), region.end(), 0);
    for (const auto id : ids) region[sim.slot_of_id()[id]] = 1;
    return sim.unbalanced_force_ratio(region);
  };
  EXPECT_NEAR(sim.unbalanced_force_ratio(), 0.8, 1e-6);
  EXPECT_NEAR(ratio_of_ids({0, 1, 2, 3, 4}), 0.8, 1e-6);
  EXPECT_NEAR(ratio_of_ids({3}), 0.0, 1e-6);
  EXPECT_NEAR(ratio_of_ids({0}), 1.0, 1e-6);
  EXPECT_NEAR(ratio_of_ids({2, 3}), 0.5, 1e-6);
  EXPECT_EQ(ratio_of_ids({}), 0.0);  // no free ball selected
}

}  // namespace
}  // namespace dembreak
