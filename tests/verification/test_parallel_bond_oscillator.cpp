// Undamped bonded oscillator (docs/model.md §1.1, §2.2–2.3, §3.3): a bonded pair vibrating along
// its normal is a linear mass–spring system.
//  * Pre-compressed: B (free) is installed with overlap u0 against A (fixed), the bond carrying
//    nothing (§2.3); the linear contact pushes B out and the bond pulls it back. B oscillates
//    about x_e = K_n u0/(K_n + k̄_n Ā) between 0 and 2 x_e < u0, so the linear contact never opens
//    and the stiffness is K_n + k̄_n Ā: T = 2π sqrt(m/(K_n + k̄_n Ā)).
//  * Stretched: both balls free, installed with a gap g and launched apart with amplitude < g, so
//    the linear contact is open throughout: T = 2π sqrt(m*/(k̄_n Ā)), m* = m_A m_B/(m_A + m_B).
// Period within 1 % of the continuous-time value (the brief's tolerance), and within 2e-6 of
// leapfrog's exact discrete period 2π Δt/(2 asin(ω Δt/2)) (which is shorter by (ω Δt)²/24 ≈ 2e-5).
//
// Energy. Leapfrog is exactly symplectic for a linear system: with mid-step velocities v± =
// v(t ± Δt/2) and U the spring energy at x(t), E_shadow = ½ m v−·v+ + U(x(t)) is conserved to
// rounding. We check that to 1e-9, and also the engine's own sim.kinetic_energy() +
// sim.strain_energy() after each cycle: it mixes v(t+Δt/2) with the linear springs at x(t+Δt) and
// the (incremental) bond state at x(t), so it oscillates at O(ω Δt) about a constant; its
// one-period averages must not drift (1e-4), and its fluctuation stays below 2 ω Δt.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "bond_helpers.h"
#include "engine/Simulation.h"
#include "specimen/BondInstaller.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using namespace dembreak::verification;

constexpr double kR = 1e-3, kRho = 2650.0, kEc = 7e9, kCement = 20e9, kLambda = 1.0;
const Vec3 kNormal = unit(Vec3{0.2, 0.3, 1.0});

struct Trace {
  std::vector<double> s;         // separation change along n, (x_B − x_A)·n − s0, at x(t)
  std::vector<double> e_shadow;  // ½ Σ m v−·v+ + U(x(t))
  std::vector<double> e_engine;  // sim.kinetic_energy() + sim.strain_energy() after the cycle
  double min_overlap = 1e300, max_overlap = -1e300;
};

/// Spring energy at x(t) from the stiffnesses computed here: linear ½ K_n U_n² if touching, bond
/// ½ k̄_n Ā (s − s_rest)². The bond carries nothing at installation, but the first cycle already
/// adds the increment v(−Δt/2) Δt (docs/model.md §3.6: initial velocities are mid-step values), so
/// its rest separation is s_rest = −(v_B − v_A)(−Δt/2)·n Δt relative to the installed one.
Trace run(Simulation& sim, int steps, double kn_linear, double k_bond, double s_install, double s_rest) {
  Trace tr;
  const std::uint32_t sa = slot_of(sim, 0), sb = slot_of(sim, 1);
  const double ma = sim.particles.mass[sa], mb = sim.particles.mass[sb];
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(slot_of(sim, 0), sa);  // two balls that barely move: no re-sorting
    const Vec3 xa = sim.particles.position[sa], xb = sim.particles.position[sb];
    const Vec3 va = sim.particles.velocity[sa], vb = sim.particles.velocity[sb];
    sim.cycle_once();
    const double dist = norm(xb - xa);
    const double overlap = 2.0 * kR - dist;
    const double s = dot(xb - xa, kNormal) - s_install;
    tr.s.push_back(s);
    tr.min_overlap = std::min(tr.min_overlap, overlap);
    tr.max_overlap = std::max(tr.max_overlap, overlap);
    const double u = (overlap > 0.0 ? 0.5 * kn_linear * overlap * overlap : 0.0) +
                     0.5 * k_bond * (s - s_rest) * (s - s_rest);
    const double ke = 0.5 * (ma * dot(va, sim.particles.velocity[sa]) + mb * dot(vb, sim.particles.velocity[sb]));
    tr.e_shadow.push_back(ke + u);
    tr.e_engine.push_back(sim.kinetic_energy() + sim.strain_energy());
  }
  return tr;
}

double leapfrog_period(double omega, double dt) { return std::numbers::pi * dt / std::asin(0.5 * omega * dt); }

/// Mean period from the upward crossings of s through `centre` (linear interpolation).
double measured_period(const std::vector<double>& s, double centre, double dt, int& crossings) {
  std::vector<double> times;
  for (std::size_t k = 1; k < s.size(); ++k) {
    const double a = s[k - 1] - centre, b = s[k] - centre;
    if (a < 0.0 && b >= 0.0) times.push_back((static_cast<double>(k - 1) + a / (a - b)) * dt);
  }
  crossings = static_cast<int>(times.size());
  if (times.size() < 2) return 0.0;
  return (times.back() - times.front()) / static_cast<double>(times.size() - 1);
}

struct EnergyStats {
  double shadow_drift = 0, engine_drift = 0, engine_fluct = 0;
};

EnergyStats energy_stats(const Trace& tr, int period_steps) {
  EnergyStats st;
  const double e0 = tr.e_shadow.front();
  for (double e : tr.e_shadow) st.shadow_drift = std::max(st.shadow_drift, std::abs(e / e0 - 1.0));
  auto mean = [&](std::size_t from) {
    double sum = 0.0;
    for (std::size_t k = from; k < from + static_cast<std::size_t>(period_steps); ++k) sum += tr.e_engine[k];
    return sum / period_steps;
  };
  const double first = mean(0), last = mean(tr.e_engine.size() - static_cast<std::size_t>(period_steps));
  st.engine_drift = std::abs(last / first - 1.0);
  for (double e : tr.e_engine) st.engine_fluct = std::max(st.engine_fluct, std::abs(e / first - 1.0));
  return st;
}

TEST(verificationParallelBondOscillator, PreCompressedLinearContactClosed) {
  const SingleThread one_thread;
  const double u0 = 1e-6;  // overlap at installation
  Simulation sim;
  PairSpec ps;
  ps.radius = kR;
  ps.density = kRho;
  ps.gap = -u0;
  ps.normal = kNormal;
  ps.contact_modulus = kEc;
  ps.timestep = 1e-8;
  ps.fix_a = true;
  ps.fix_b = false;
  ASSERT_EQ(build_bonded_pair(sim, ps, constant_bond(kCement, 5.0, kLambda, 1e15, 1e15)).installed, 1u);
  const auto bc = BondConstants::of(kR, kR, kLambda, kCement, 5.0);
  const double kn_linear = 2.0 * kEc * kR;  // pfc4, equal balls (docs/model.md §1.2 A)
  const double k_bond = bc.kn * bc.area;
  const double m = ball_mass(kR, kRho);
  const double omega = std::sqrt((kn_linear + k_bond) / m);
  const double period = 2.0 * std::numbers::pi / omega;
  const double x_e = kn_linear * u0 / (kn_linear + k_bond);
  ASSERT_LT(2.0 * x_e, u0) << "set-up: the contact would open";
  const double dt = sim.integration.fixed_timestep;
  const int period_steps = static_cast<int>(std::lround(period / dt));
  const Trace tr = run(sim, 10 * period_steps, kn_linear, k_bond, 2.0 * kR - u0, 0.0);
  int crossings = 0;
  const double t_meas = measured_period(tr.s, x_e, dt, crossings);
  const EnergyStats es = energy_stats(tr, period_steps);
  const double amp = 0.5 * (*std::max_element(tr.s.begin(), tr.s.end()) - *std::min_element(tr.s.begin(), tr.s.end()));
  std::printf("  pre-compressed: T %.6e s (expected %.6e, %+.2e rel, %d crossings), amplitude %.4e m (x_e %.4e), "
              "overlap in [%.3e, %.3e] m; shadow energy drift %.1e, engine KE+strain drift %.1e, fluctuation %.2e "
              "(omega dt %.2e)\n",
              t_meas, period, t_meas / period - 1.0, crossings, amp, x_e, tr.min_overlap, tr.max_overlap,
              es.shadow_drift, es.engine_drift, es.engine_fluct, omega * dt);
  EXPECT_GE(crossings, 9);
  EXPECT_NEAR(t_meas / period, 1.0, 1e-2);
  EXPECT_NEAR(t_meas / leapfrog_period(omega, dt), 1.0, 2e-6);
  EXPECT_NEAR(amp / x_e, 1.0, 1e-3);
  EXPECT_GT(tr.min_overlap, 0.0) << "the linear contact opened";
  EXPECT_LT(es.shadow_drift, 1e-9);
  EXPECT_LT(es.engine_drift, 1e-4);
  EXPECT_LT(es.engine_fluct, 2.0 * omega * dt);
  EXPECT_EQ(sim.bonds.bond(0).state, BondState::intact);
}

TEST(verificationParallelBondOscillator, StretchedLinearContactOpen) {
  const SingleThread one_thread;
  const double gap = 2e-6, amplitude = 1e-6;
  Simulation sim;
  PairSpec ps;
  ps.radius = kR;
  ps.density = kRho;
  ps.gap = gap;
  ps.normal = kNormal;
  ps.contact_modulus = kEc;
  ps.timestep = 1e-8;
  ps.fix_a = false;
  ps.fix_b = false;
  ASSERT_EQ(build_bonded_pair(sim, ps, constant_bond(kCement, 5.0, kLambda, 1e15, 1e15)).installed, 1u);
  const auto bc = BondConstants::of(kR, kR, kLambda, kCement, 5.0);
  const double k_bond = bc.kn * bc.area;
  const double m = ball_mass(kR, kRho), m_star = m * m / (m + m);
  const double omega = std::sqrt(k_bond / m_star);
  const double period = 2.0 * std::numbers::pi / omega;
  // Launch apart with relative speed ω a (each ball half of it, total momentum zero).
  const double vrel = omega * amplitude;
  velocity_of(sim, 0) = (-0.5 * vrel) * kNormal;
  velocity_of(sim, 1) = (0.5 * vrel) * kNormal;
  const double dt = sim.integration.fixed_timestep;
  const int period_steps = static_cast<int>(std::lround(period / dt));
  const double s_rest = -vrel * dt;
  const Trace tr = run(sim, 10 * period_steps, 2.0 * kEc * kR, k_bond, 2.0 * kR + gap, s_rest);
  int crossings = 0;
  const double t_meas = measured_period(tr.s, s_rest, dt, crossings);
  const EnergyStats es = energy_stats(tr, period_steps);
  const double amp = 0.5 * (*std::max_element(tr.s.begin(), tr.s.end()) - *std::min_element(tr.s.begin(), tr.s.end()));
  std::printf("  stretched: T %.6e s (expected %.6e, %+.2e rel, %d crossings), amplitude %.4e m, gap in [%.3e, %.3e] m; "
              "shadow energy drift %.1e, engine KE+strain drift %.1e, fluctuation %.2e (omega dt %.2e)\n",
              t_meas, period, t_meas / period - 1.0, crossings, amp, -tr.max_overlap, -tr.min_overlap, es.shadow_drift,
              es.engine_drift, es.engine_fluct, omega * dt);
  EXPECT_GE(crossings, 9);
  EXPECT_NEAR(t_meas / period, 1.0, 1e-2);
  EXPECT_NEAR(t_meas / leapfrog_period(omega, dt), 1.0, 2e-6);
  EXPECT_NEAR(amp / amplitude, 1.0, 1e-3);
  EXPECT_LT(tr.max_overlap, 0.0) << "the linear contact closed";
  EXPECT_LT(es.shadow_drift, 1e-9);
  EXPECT_LT(es.engine_drift, 1e-4);
  EXPECT_LT(es.engine_fluct, 2.0 * omega * dt);
  // Momentum: equal and opposite bond forces.
  const Vec3 p = sim.particles.mass[0] * sim.particles.velocity[0] + sim.particles.mass[1] * sim.particles.velocity[1];
  EXPECT_LT(norm(p), 1e-12 * m * vrel);
}

}  // namespace
