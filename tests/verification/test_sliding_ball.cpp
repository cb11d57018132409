// A ball launched without spin along a frictional wall under gravity (docs/model.md §1.1, §4.1):
// while it slips, Coulomb friction μ m g decelerates it at μ g and spins it up at
// 5 μ g / (2 R); slip ends when v = ω R, at the rolling speed 5/7 v0.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "engine/Simulation.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using dembreak::verification::ball_mass;

struct Fit {
  double slope = 0.0;
};

Fit linear_fit(const std::vector<double>& t, const std::vector<double>& y) {
  const double n = static_cast<double>(t.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sy += y[k];
    stt += t[k] * t[k];
    sty += t[k] * y[k];
  }
  return {(n * sty - st * sy) / (n * stt - st * st)};
}

void run_sliding(double mu, double v0, StiffnessConvention convention) {
  const dembreak::verification::SingleThread one_thread;
  const double r = 1e-3, rho = 2650.0, g = 9.81;
  Simulation sim;
  sim.contact_law.linear.convention = convention;
  sim.contact_law.linear.modulus = 1e8;
  sim.contact_law.linear.kn_over_ks = 5.0;
  sim.integration.local_damping = 0.0;
  sim.integration.gravity = Vec3{0, 0, -g};
  sim.domain.lo = Vec3{-1, -1, -1};
  sim.domain.hi = Vec3{1, 1, 1};
  sim.walls.emplace_back("floor", Vec3{0, 0, 0}, Vec3{0, 0, 1});
  sim.walls.back().friction = mu;

  const double m = ball_mass(r, rho);
  const double kn = sim.contact_law.linear.wall(r, 1.0).kn;
  const double u_static = m * g / kn;
  ParticleInit p;
  p.position = Vec3{0, 0, r - u_static};
  p.radius = r;
  p.density = rho;
  p.velocity = Vec3{v0, 0, 0};
  p.friction = mu;
  sim.particles.add(p);

  const double t_slip = 2.0 * v0 / (7.0 * mu * g);  // v0 − μ g t = (5/2) μ g t
  std::vector<double> ts, vs, ws;
  double t_stick = -1.0;
  const auto& wc = sim.walls[0].contacts;
  while (sim.time < 2.0 * t_slip) {
    sim.cycle_once();
    // Velocities are at t − Δt/2 after the step.
    const double t_half = sim.time - 0.5 * sim.dt;
    const bool sliding = !wc.empty() && (wc[0].history.state & bits(ContactState::sliding));
    if (sliding) {
      ts.push_back(t_half);
      vs.push_back(sim.particles.velocity[0].x);
      ws.push_back(sim.particles.angular_velocity[0].y);
    } else if (!ts.empty() && t_stick < 0.0) {
      t_stick = sim.time;
    }
    ASSERT_FALSE(wc.empty());
    ASSERT_GT(wc[0].kn, 0.0) << "ball left the wall";
  }
  ASSERT_GT(ts.size(), 50u);
  // Fit the middle 80 % of the slip phase (away from the elastic build-up and the transition).
  const std::size_t k0 = ts.size() / 10, k1 = ts.size() - ts.size() / 10;
  const std::vector<double> tm(ts.begin() + static_cast<long>(k0), ts.begin() + static_cast<long>(k1));
  const std::vector<double> vm(vs.begin() + static_cast<long>(k0), vs.begin() + static_cast<long>(k1));
  const std::vector<double> wm(ws.begin() + static_cast<long>(k0), ws.begin() + static_cast<long>(k1));
  const double decel = -linear_fit(tm, vm).slope;
  const double spin_acc = linear_fit(tm, wm).slope;

  // Rolling speed: mean over the second half of the run (the stuck shear spring keeps a small
  // tangential vibration, ~1e-3 v0, that the mean removes).
  double v_sum = 0.0, w_sum = 0.0;
  const int n_avg = 2000;
  for (int k = 0; k < n_avg; ++k) {
    sim.cycle_once();
    v_sum += sim.particles.velocity[0].x;
    w_sum += sim.particles.angular_velocity[0].y;
  }
  const double v_roll = v_sum / n_avg, w_roll = w_sum / n_avg;
  const double arm = r - 0.5 * u_static;

  std::printf("  mu %.2f: deceleration %.6f (expected %.6f), spin-up %.4f (expected %.4f), slip ended %.4e s "
              "(expected %.4e), rolling v %.6f (expected %.6f), v/(omega a) %.6f\n",
              mu, decel, mu * g, spin_acc, 2.5 * mu * g * arm / (r * r), t_stick, t_slip, v_roll, 5.0 / 7.0 * v0,
              v_roll / (w_roll * arm));
  // 1 %: the slip phase is exact Coulomb friction at F_n = m g; leapfrog integrates a constant
  // force exactly, so only rounding and the fitted window enter.
  EXPECT_NEAR(decel / (mu * g), 1.0, 0.01);
  // 1 %: torque μ m g a on I = (2/5) m R²; the arm a = R − U/2 differs from R by 1e-6 relative.
  EXPECT_NEAR(spin_acc / (2.5 * mu * g * arm / (r * r)), 1.0, 0.01);
  // 1 %: end of slip is detected to within one step (~0.3 % of t_slip here).
  EXPECT_NEAR(t_stick / t_slip, 1.0, 0.01);
  // 1 %: rolling speed v0 / (1 + m a²/I) = 5/7 v0 up to the 1e-6 arm correction.
  EXPECT_NEAR(v_roll / (5.0 / 7.0 * v0), 1.0, 0.01);
  // 1 %: rolling without slip means v = ω a.
  EXPECT_NEAR(v_roll / (w_roll * arm), 1.0, 0.01);
  // Normal direction undisturbed: the ball stays at its static overlap (no damping to hide a jump).
  EXPECT_NEAR(sim.particles.position[0].z, r - u_static, 0.05 * u_static);
}

TEST(verificationSlidingBall, Pfc4Mu05) { run_sliding(0.5, 0.1, StiffnessConvention::pfc4); }
TEST(verificationSlidingBall, Pfc4Mu02) { run_sliding(0.2, 0.05, StiffnessConvention::pfc4); }
TEST(verificationSlidingBall, Pfc5Mu10) { run_sliding(1.0, 0.2, StiffnessConvention::pfc5); }

}  // namespace
