// The Hertz–Mindlin law (docs/model.md §1.4) against closed forms: an elastic Hertz impact (contact
// duration, peak overlap and peak force, restitution 1) of two balls and of a ball on a wall, and
// the Mindlin–Deresiewicz tangential stiffness of a ball dragged along a wall and past a ball.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/Simulation.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using dembreak::verification::ball_mass;
using dembreak::verification::unit;

ContactLaw hertz(double g, double nu) {
  ContactLaw law;
  law.model = ContactModel::hertz_mindlin;
  law.hertz.shear_modulus = g;
  law.hertz.poisson_ratio = nu;
  return law;
}

/// ∫₀¹ dx / √(1 − x^{5/2}): the Hertz impact lasts t_c = 2 I U_max / v (substitution x = U/U_max in
/// the energy integral); midpoint rule after u = 1 − x, whose end singularity ~ u^{−1/2} is removed
/// by x = 1 − s², dx = 2s ds.
double hertz_time_integral() {
  const int n = 200000;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5) / n, x = 1.0 - s * s;
    sum += 2.0 * s / std::sqrt(1.0 - std::pow(x, 2.5));
  }
  return sum / n;
}

struct HertzClosedForm {
  double max_overlap, duration, peak_force;
};

/// Elastic Hertz impact of reduced mass m*, reduced radius R*, modulus E*, approach speed v
/// (Johnson, Contact Mechanics §11.4): ½ m* v² = (8/15) E* √R* U_max^{5/2}.
HertzClosedForm hertz_impact(double mstar, double rstar, double estar, double v) {
  const double umax = std::pow(15.0 * mstar * v * v / (16.0 * estar * std::sqrt(rstar)), 0.4);
  return {umax, 2.0 * hertz_time_integral() * umax / v, (4.0 / 3.0) * estar * std::sqrt(rstar) * std::pow(umax, 1.5)};
}

struct Measured {
  double duration = 0.0, max_overlap = 0.0, peak_force = 0.0, restitution = 0.0;
};

void check(const Measured& m, const HertzClosedForm& e) {
  // 1 %: dt = t_c/400 leaves a time-discretisation error well under 0.5 % (the crossings are
  // interpolated); a wrong R̄, E* or exponent is off by tens of percent.
  EXPECT_NEAR(m.duration / e.duration, 1.0, 0.01) << "duration " << m.duration << " s, expected " << e.duration;
  EXPECT_NEAR(m.max_overlap / e.max_overlap, 1.0, 0.01);
  EXPECT_NEAR(m.peak_force / e.peak_force, 1.0, 0.01);
  // An undamped Hertz spring is elastic (it stores ∫F dU and gives it back).
  EXPECT_NEAR(m.restitution, 1.0, 0.01);
  std::printf("  duration ratio %.6f, peak overlap ratio %.6f, peak force ratio %.6f, restitution %.6f\n",
              m.duration / e.duration, m.max_overlap / e.max_overlap, m.peak_force / e.peak_force, m.restitution);
}

/// Tracks the zero crossings of an overlap (linear interpolation) and its peak.
struct ImpactTracker {
  double u_prev = -1.0, t_prev = 0.0, t_start = -1.0, t_end = -1.0;
  Measured m;
  void sample(double u, double t, double force) {
    m.max_overlap = std::max(m.max_overlap, u);
    m.peak_force = std::max(m.peak_force, force);
    if (t_start < 0.0 && u_prev <= 0.0 && u > 0.0) t_start = t_prev + (t - t_prev) * (-u_prev) / (u - u_prev);
    if (t_start >= 0.0 && u_prev > 0.0 && u <= 0.0) t_end = t_prev + (t - t_prev) * u_prev / (u_prev - u);
    u_prev = u;
    t_prev = t;
  }
};

Measured impact_of_two_balls(const ContactLaw& law, double ra, double rb, double rho, const Vec3& direction,
                             double approach, double dt) {
  const dembreak::verification::SingleThread one_thread;
  Simulation sim;
  sim.contact_law = law;
  sim.integration.local_damping = 0.0;
  sim.integration.gravity = Vec3{};
  sim.integration.fixed_timestep = dt;
  sim.domain.lo = Vec3{-0.05, -0.05, -0.05};
  sim.domain.hi = Vec3{0.05, 0.05, 0.05};
  const double ma = ball_mass(ra, rho), mb = ball_mass(rb, rho);
  const Vec3 n = unit(direction);
  const double gap = 0.02 * std::min(ra, rb);
  ParticleInit a;
  a.position = (-(ra + 0.5 * gap)) * n;
  a.radius = ra;
  a.density = rho;
  a.velocity = (mb / (ma + mb) * approach) * n;
  ParticleInit b = a;
  b.position = (rb + 0.5 * gap) * n;
  b.radius = rb;
  b.velocity = (-ma / (ma + mb) * approach) * n;
  sim.particles.add(a);
  sim.particles.add(b);
  ImpactTracker track;
  for (int k = 0; k < 200000 && track.t_end < 0.0; ++k) {
    sim.cycle_once();
    const double u = ra + rb - norm(sim.particles.position[1] - sim.particles.position[0]);
    const double f = sim.contacts.size() > 0 ? norm(sim.contacts.force_on_b[0]) : 0.0;
    track.sample(u, sim.time, f);
  }
  EXPECT_GT(track.t_end, 0.0) << "balls never separated";
  sim.cycle(10);
  track.m.duration = track.t_end - track.t_start;
  track.m.restitution = dot(sim.particles.velocity[1] - sim.particles.velocity[0], n) / approach;
  return track.m;
}

TEST(verificationHertzMindlin, ImpactOfEqualBalls) {
  const double g = 2e9, nu = 0.25, r = 1e-3, rho = 2650.0, v = 0.5;
  const double m = ball_mass(r, rho);
  // Two grains of one material: E* = E / (2(1 − ν²)) = G/(1 − ν); R* = R/2.
  const HertzClosedForm e = hertz_impact(0.5 * m, 0.5 * r, g / (1.0 - nu), v);
  check(impact_of_two_balls(hertz(g, nu), r, r, rho, Vec3{1, 0, 0}, v, e.duration / 400.0), e);
}

TEST(verificationHertzMindlin, ObliqueImpactOfUnequalBalls) {
  const double g = 15e9, nu = 0.1, ra = 1.3e-3, rb = 0.4e-3, rho = 2650.0, v = 0.2;
  const double ma = ball_mass(ra, rho), mb = ball_mass(rb, rho);
  const HertzClosedForm e = hertz_impact(ma * mb / (ma + mb), ra * rb / (ra + rb), g / (1.0 - nu), v);
  check(impact_of_two_balls(hertz(g, nu), ra, rb, rho, Vec3{1, 2, 2}, v, e.duration / 400.0), e);
}

TEST(verificationHertzMindlin, ImpactOnWall) {
  const dembreak::verification::SingleThread one_thread;
  const double g = 5e9, nu = 0.3, r = 0.8e-3, rho = 2650.0, v = 0.3;
  // A ball on a wall meets its mirror image (R̄ = R, docs/model.md §1.4): R* = R/2, the wall does not move.
  const HertzClosedForm e = hertz_impact(ball_mass(r, rho), 0.5 * r, g / (1.0 - nu), v);
  Simulation sim;
  sim.contact_law = hertz(g, nu);
  sim.integration.local_damping = 0.0;
  sim.integration.gravity = Vec3{};
  sim.integration.fixed_timestep = e.duration / 400.0;
  sim.domain.lo = Vec3{-0.01, -0.01, 0.0};
  sim.domain.hi = Vec3{0.01, 0.01, 0.02};
  sim.walls.emplace_back("floor", Vec3{0, 0, 0}, Vec3{0, 0, 1});
  ParticleInit b;
  b.position = Vec3{0, 0, 1.02 * r};
  b.radius = r;
  b.density = rho;
  b.velocity = Vec3{0, 0, -v};
  sim.particles.add(b);
  ImpactTracker track;
  for (int k = 0; k < 200000 && track.t_end < 0.0; ++k) {
    sim.cycle_once();
    track.sample(r - sim.particles.position[0].z, sim.time, sim.walls[0].normal_force);
  }
  ASSERT_GT(track.t_end, 0.0) << "ball never left the wall";
  sim.cycle(10);
  track.m.duration = track.t_end - track.t_start;
  track.m.restitution = sim.particles.velocity[0].z / v;
  check(track.m, e);
}

/// Mindlin–Deresiewicz without slip: K_s = 8 G* a, a = √(R* U), G* = G / (2(2 − ν)) for two grains
/// of one material (Johnson §7.2); at constant U the shear force grows by K_s per unit of tangential
/// displacement until μ F_n caps it.
TEST(verificationHertzMindlin, TangentialStiffnessOnWall) {
  const dembreak::verification::SingleThread one_thread;
  const double g = 3e9, nu = 0.2, r = 1e-3, u = 2e-6, v_t = 1e-3;
  Simulation sim;
  sim.contact_law = hertz(g, nu);
  sim.integration.gravity = Vec3{};
  sim.domain.lo = Vec3{-0.01, -0.01, 0.0};
  sim.domain.hi = Vec3{0.01, 0.01, 0.02};
  sim.walls.emplace_back("floor", Vec3{0, 0, 0}, Vec3{0, 0, 1});
  sim.walls[0].friction = 10.0;
  ParticleInit b;
  b.position = Vec3{0, 0, r - u};
  b.radius = r;
  b.density = 2650.0;
  b.velocity = Vec3{v_t, 0, 0};
  b.friction = 10.0;
  b.flags = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
  sim.particles.add(b);
  const int steps = 50;
  sim.cycle(steps);
  const double rstar = 0.5 * r, estar = g / (1.0 - nu), gstar = g / (2.0 * (2.0 - nu));
  const double ks = 8.0 * gstar * std::sqrt(rstar * u);
  const double fn = (4.0 / 3.0) * estar * std::sqrt(rstar) * std::pow(u, 1.5);
  const WallContact& c = sim.walls[0].contacts.at(0);
  // The first cycle sets up the contact and already increments F_s, so all `steps` increments count.
  EXPECT_NEAR(c.fn / fn, 1.0, 1e-12);
  EXPECT_NEAR(-c.history.shear_force.x / (ks * v_t * steps * sim.dt), 1.0, 1e-12);
  EXPECT_NEAR(c.kn / (2.0 * estar * std::sqrt(rstar * u)), 1.0, 1e-12);  // dF_n/dU = 2E*√(R*U)

  // Coulomb cap: μ = 0.05 slides at μ F_n.
  sim.walls[0].friction = 0.05;
  sim.cycle(1);
  EXPECT_NEAR(norm(sim.walls[0].contacts.at(0).history.shear_force) / (0.05 * fn), 1.0, 1e-12);
}

TEST(verificationHertzMindlin, TangentialStiffnessBetweenBalls) {
  const dembreak::verification::SingleThread one_thread;
  const double g = 3e9, nu = 0.2, ra = 1e-3, rb = 0.6e-3, u = 1e-6, v_t = 1e-4;
  Simulation sim;
  sim.contact_law = hertz(g, nu);
  sim.integration.gravity = Vec3{};
  sim.domain.lo = Vec3{-0.01, -0.01, -0.01};
  sim.domain.hi = Vec3{0.01, 0.01, 0.01};
  ParticleInit a;
  a.position = Vec3{};
  a.radius = ra;
  a.density = 2650.0;
  a.friction = 10.0;
  a.flags = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
  ParticleInit b = a;
  b.position = Vec3{0, 0, ra + rb - u};
  b.radius = rb;
  b.velocity = Vec3{v_t, 0, 0};
  sim.particles.add(a);
  sim.particles.add(b);
  const int steps = 20;
  sim.cycle(steps);
  const double rstar = ra * rb / (ra + rb), gstar = g / (2.0 * (2.0 - nu));
  const double ks = 8.0 * gstar * std::sqrt(rstar * u);
  // B moves v_t steps Δt ~ 1e-10 m against a lever of R_A + R_B: the normal tilts by ~1e-7 rad, so U
  // and the direction of F_s change at the 1e-12 level. The stored F_s (force on B, the history)
  // opposes B's motion; the total force is no measure of it, F_n being ~1e7 F_s here.
  EXPECT_NEAR(-sim.contacts.shear_force.at(0).x / (ks * v_t * steps * sim.dt), 1.0, 1e-9);
}

}  // namespace
