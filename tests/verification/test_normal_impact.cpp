// Two-ball normal impact, undamped and frictionless (docs/model.md §1.1, §3.3): the linear spring
// gives a half-sine contact of duration t_c = π sqrt(m*/K_n) and coefficient of restitution 1.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <numbers>

#include "engine/Simulation.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using dembreak::verification::ball_mass;
using dembreak::verification::unit;

struct ImpactCase {
  LinearContact law;
  double ra, rb, rho_a, rho_b;
  Vec3 direction;    // line of centres, A → B
  double approach;   // relative approach speed [m/s]
  double kn_expected;  // closed-form K_n of docs/model.md §1.2
};

struct ImpactResult {
  double duration = 0.0, expected_duration = 0.0;
  double restitution = 0.0;
  double max_overlap = 0.0, expected_max_overlap = 0.0;
  double momentum_error = 0.0;  // |Δp| / p_scale
};

ImpactResult run_impact(const ImpactCase& c) {
  const dembreak::verification::SingleThread one_thread;
  Simulation sim;
  sim.contact_law.linear = c.law;
  sim.integration.local_damping = 0.0;
  sim.integration.gravity = Vec3{};
  const double ma = ball_mass(c.ra, c.rho_a), mb = ball_mass(c.rb, c.rho_b);
  const double mstar = ma * mb / (ma + mb);
  const double tc = std::numbers::pi * std::sqrt(mstar / c.kn_expected);
  sim.integration.fixed_timestep = tc / 200.0;
  sim.domain.lo = Vec3{-0.05, -0.05, -0.05};
  sim.domain.hi = Vec3{0.05, 0.05, 0.05};

  const Vec3 n = unit(c.direction);
  const double gap = 0.02 * std::min(c.ra, c.rb);
  // Velocities in the centre-of-mass frame, so the pair does not drift.
  const Vec3 va = (mb / (ma + mb) * c.approach) * n, vb = (-ma / (ma + mb) * c.approach) * n;
  ParticleInit a;
  a.position = (-(c.ra + 0.5 * gap)) * n;
  a.radius = c.ra;
  a.density = c.rho_a;
  a.velocity = va;
  ParticleInit b = a;
  b.position = (c.rb + 0.5 * gap) * n;
  b.radius = c.rb;
  b.density = c.rho_b;
  b.velocity = vb;
  sim.particles.add(a);
  sim.particles.add(b);

  auto overlap = [&] { return c.ra + c.rb - norm(sim.particles.position[1] - sim.particles.position[0]); };
  const Vec3 p0 = ma * va + mb * vb;

  ImpactResult r;
  r.expected_duration = tc;
  r.expected_max_overlap = c.approach * std::sqrt(mstar / c.kn_expected);
  double u_prev = overlap(), t_prev = sim.time;
  double t_start = -1.0, t_end = -1.0;
  for (int k = 0; k < 100000 && t_end < 0.0; ++k) {
    sim.cycle_once();
    const double u = overlap(), t = sim.time;  // positions x(t) after the step
    r.max_overlap = std::max(r.max_overlap, u);
    // Linear interpolation of the zero crossings of the overlap.
    if (t_start < 0.0 && u_prev <= 0.0 && u > 0.0) t_start = t_prev + (t - t_prev) * (-u_prev) / (u - u_prev);
    if (t_start >= 0.0 && u_prev > 0.0 && u <= 0.0) t_end = t_prev + (t - t_prev) * u_prev / (u_prev - u);
    u_prev = u;
    t_prev = t;
  }
  EXPECT_GT(t_start, 0.0) << "balls never touched";
  EXPECT_GT(t_end, 0.0) << "balls never separated";
  sim.cycle(10);  // free flight: velocities are final
  r.duration = t_end - t_start;
  const Vec3 vrel = sim.particles.velocity[1] - sim.particles.velocity[0];
  r.restitution = dot(vrel, n) / c.approach;  // rebound (separating) speed / approach speed
  const Vec3 p1 = ma * sim.particles.velocity[0] + mb * sim.particles.velocity[1];
  r.momentum_error = norm(p1 - p0) / (mstar * c.approach);
  return r;
}

void check(const ImpactResult& r) {
  // 1 %: dt = t_c/200 leaves a time-discretisation error O(dt/t_c) < 0.5 % even without the
  // interpolation of the crossings; a wrong m*, K_n or force sign is off by tens of percent.
  EXPECT_NEAR(r.duration / r.expected_duration, 1.0, 0.01)
      << "duration " << r.duration << " s, expected " << r.expected_duration << " s";
  // 1 %: an undamped linear spring is elastic; leapfrog's onset/release error is O((ω dt)²).
  EXPECT_NEAR(r.restitution, 1.0, 0.01);
  // 1 %: peak overlap v sqrt(m*/K_n) of the half sine, same discretisation argument.
  EXPECT_NEAR(r.max_overlap / r.expected_max_overlap, 1.0, 0.01);
  // Action = reaction: internal forces cannot change the total momentum (rounding only).
  EXPECT_LT(r.momentum_error, 1e-12);
  ::testing::Test::RecordProperty("duration_ratio", std::to_string(r.duration / r.expected_duration));
  ::testing::Test::RecordProperty("restitution", std::to_string(r.restitution));
  std::printf("  duration %.6e s (expected %.6e, ratio %.6f), restitution %.9f, peak overlap ratio %.6f\n",
              r.duration, r.expected_duration, r.duration / r.expected_duration, r.restitution,
              r.max_overlap / r.expected_max_overlap);
}

TEST(verificationNormalImpact, Pfc4EqualBalls) {
  ImpactCase c;
  c.law.convention = StiffnessConvention::pfc4;
  c.law.modulus = 1e8;
  c.ra = c.rb = 1e-3;
  c.rho_a = c.rho_b = 2650.0;
  c.direction = Vec3{1, 0, 0};
  c.approach = 0.2;
  c.kn_expected = 2.0 * c.law.modulus * c.ra;  // 2 E_c R
  check(run_impact(c));
}

TEST(verificationNormalImpact, Pfc4UnequalBallsOblique) {
  ImpactCase c;
  c.law.convention = StiffnessConvention::pfc4;
  c.law.modulus = 7e9;
  c.ra = 1.3e-3;
  c.rb = 0.4e-3;
  c.rho_a = 2650.0;
  c.rho_b = 5000.0;
  c.direction = Vec3{1, 2, 2};
  c.approach = 0.5;
  c.kn_expected = 4.0 * c.law.modulus * c.ra * c.rb / (c.ra + c.rb);
  check(run_impact(c));
}

TEST(verificationNormalImpact, ConstantStiffness) {
  ImpactCase c;
  c.law.convention = StiffnessConvention::constant;
  c.law.kn = 5e5;
  c.law.ks = 1e5;
  c.ra = 0.8e-3;
  c.rb = 1.1e-3;
  c.rho_a = c.rho_b = 2650.0;
  c.direction = Vec3{0, -1, 1};
  c.approach = 0.1;
  c.kn_expected = c.law.kn;
  check(run_impact(c));
}

}  // namespace
