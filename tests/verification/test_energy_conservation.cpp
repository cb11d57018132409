// Energy conservation of the undamped, frictionless linear contact model under leapfrog
// (docs/model.md §1.1, §3.3): with α = 0 and μ = 0 every force is conservative (the springs have
// potential ½ K_n U_n²), so kinetic + strain energy must stay constant in a dense packing.
//
// How the energy is evaluated: leapfrog velocities live at half steps, positions at whole steps.
// Adding ½ m v(t+Δt/2)² to the strain energy at x(t) mixes two times and makes the total
// oscillate at O(ω Δt) relative, which would swamp a 1e-3 test. Leapfrog is algebraically
// velocity Verlet, whose whole-step velocity is v(t) = ½ (v(t−Δt/2) + v(t+Δt/2)) exactly, and
// E(t) = ½ m v(t)² + U(x(t)) is its conserved (to O((ω Δt)²), without secular drift) energy.
// We therefore store v(t−Δt/2) and x(t) before each cycle, read v(t+Δt/2) after it, and compute U
// at x(t) by an independent O(N²) sum. The remaining bounded O((ω Δt)²) fluctuation is averaged
// over a window of steps at the start and at the end; the drift is the change of the averages.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "specimen/RandomPacking.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;

/// Strain energy at positions x: Σ ½ K_n U_n² over overlapping pairs and ball–wall contacts.
double potential_energy(const Simulation& sim, const std::vector<Vec3>& x) {
  const auto& r = sim.particles.radius;
  double e = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      Vec3 d = x[j] - x[i];
      sim.domain.minimum_image(d);
      const double u = r[i] + r[j] - norm(d);
      if (u > 0.0) e += 0.5 * sim.contact_law.linear.pair(r[i], r[j], 1.0, 1.0).kn * u * u;
    }
    for (const auto& w : sim.walls) {
      const double u = r[i] - w.distance(x[i]);
      if (u > 0.0) e += 0.5 * sim.contact_law.linear.wall(r[i], 1.0).kn * u * u;
    }
  }
  return e;
}

double kinetic_energy(const Simulation& sim, const std::vector<Vec3>& v, const std::vector<Vec3>& w) {
  double e = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i)
    e += 0.5 * (sim.particles.mass[i] * norm2(v[i]) + sim.particles.inertia[i] * norm2(w[i]));
  return e;
}

struct EnergyRun {
  double drift = 0.0;        // |⟨E⟩_end − ⟨E⟩_start| / ⟨E⟩_start, whole-step energy
  double signed_drift = 0.0;
  double strain_mismatch = 0.0;  // max |strain_energy() − O(N²) sum| / E at the same positions
  double fluctuation = 0.0;  // max |E − ⟨E⟩_start| / ⟨E⟩_start within the windows
  double naive_drift = 0.0;  // same drift from sim.kinetic_energy() + sim.strain_energy()
  double naive_fluctuation = 0.0;
  std::size_t touching = 0;
  std::uint64_t rebuilds = 0;
  std::size_t balls = 0;
};

EnergyRun run_energy(bool periodic, std::uint64_t seed, double dt_fraction) {
  // 300 balls: one thread is as fast, and immune to a loaded machine's barriers.
  const dembreak::verification::SingleThread one_thread;
  const double len = 13e-3;
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 1e8;
  sim.domain.lo = Vec3{0, 0, 0};
  sim.domain.hi = Vec3{len, len, len};
  if (periodic) {
    sim.domain.periodic = {true, true, true};
  } else {
    dembreak::verification::add_box_walls(sim, sim.domain.lo, sim.domain.hi, 0.0);
  }
  // Dense packing: insert at half size, expand ×2 under the default damping (α = 0.7).
  Random rng(seed);
  PackSettings ps;
  ps.lo = sim.domain.lo;
  ps.hi = sim.domain.hi;
  ps.radius_min = 0.8e-3;
  ps.radius_max = 1.2e-3;
  ps.radius_scale = 0.5;
  // Full-size solid fraction: 0.59 walled (jammed by the walls), 0.67 periodic (above
  // frictionless random close packing, so the expanded packing stays jammed without walls).
  ps.count = periodic ? 340 : 300;
  ps.friction = 0.0;
  pack_random(sim, ps, rng);
  expand_radii(sim, 2.0, 1500, 15);
  sim.cycle(500);

  // Now conservative: no damping, no friction anywhere, random velocities.
  sim.integration.local_damping = 0.0;
  for (auto& mu : sim.particles.friction) mu = 0.0;
  for (auto& w : sim.walls) w.friction = 0.0;
  sim.update_time_step();
  sim.integration.fixed_timestep = dt_fraction * sim.dt;
  sim.integration.timestep_interval = 0;
  sim.update_time_step();
  const std::size_t n = sim.particles.size();
  const double u0 = sim.strain_energy();
  double m_total = 0.0;
  for (double m : sim.particles.mass) m_total += m;
  const double speed = std::sqrt(2.0 * u0 / m_total);  // KE comparable to the stored strain energy
  for (std::size_t i = 0; i < n; ++i) {
    sim.particles.velocity[i] = Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)} * speed;
    // Without friction nothing exerts a moment: spins stay constant and would only dilute the
    // relative drift, so they are left at zero.
    sim.particles.angular_velocity[i] = Vec3{};
  }

  const int total_steps = 10000, window = 500;
  std::vector<double> e_start, e_end, naive_start, naive_end;
  // Kept by particle id (ids are 0..n−1 here): a rebuild inside the cycle may re-sort the slots.
  std::vector<Vec3> x_by_id(n), v_by_id(n), x(n), v_mid(n);
  std::size_t touching = 0;
  double strain_mismatch = 0.0;
  for (int k = 0; k < total_steps; ++k) {
    const bool in_window = k < window || k >= total_steps - window;
    if (in_window) {
      for (std::size_t s = 0; s < n; ++s) {
        x_by_id[sim.particles.id[s]] = sim.particles.position[s];
        v_by_id[sim.particles.id[s]] = sim.particles.velocity[s];
      }
    }
    sim.cycle_once();
    if (!in_window) continue;
    for (std::size_t s = 0; s < n; ++s) {
      const std::uint64_t id = sim.particles.id[s];
      x[s] = x_by_id[id];
      v_mid[s] = 0.5 * (v_by_id[id] + sim.particles.velocity[s]);
    }
    const double e = kinetic_energy(sim, v_mid, sim.particles.angular_velocity) + potential_energy(sim, x);
    const double naive = sim.kinetic_energy() + sim.strain_energy();
    // The engine's strain energy against the independent sum at the same (current) positions.
    const double u_now = potential_energy(sim, sim.particles.position);
    strain_mismatch = std::max(strain_mismatch, std::abs(sim.strain_energy() - u_now) / e);
    (k < window ? e_start : e_end).push_back(e);
    (k < window ? naive_start : naive_end).push_back(naive);
    touching = std::max(touching, sim.touching_contacts());
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double a : v) s += a;
    return s / static_cast<double>(v.size());
  };
  EnergyRun out;
  const double e0 = mean(e_start), n0 = mean(naive_start);
  out.drift = std::abs(mean(e_end) - e0) / e0;
  out.signed_drift = (mean(e_end) - e0) / e0;
  out.naive_drift = std::abs(mean(naive_end) - n0) / n0;
  for (double e : e_start) out.fluctuation = std::max(out.fluctuation, std::abs(e - e0) / e0);
  for (double e : e_end) out.fluctuation = std::max(out.fluctuation, std::abs(e - e0) / e0);
  for (double e : naive_start) out.naive_fluctuation = std::max(out.naive_fluctuation, std::abs(e - n0) / n0);
  for (double e : naive_end) out.naive_fluctuation = std::max(out.naive_fluctuation, std::abs(e - n0) / n0);
  out.touching = touching;
  out.strain_mismatch = strain_mismatch;
  out.rebuilds = sim.counters.rebuilds;
  out.balls = n;
  std::printf("  %zu balls, %s, dt = %.3f x auto: drift %+.3e (max fluctuation %.3e); half-step KE + strain: "
              "drift %.3e (fluctuation %.3e); strain_energy() vs O(N^2) %.2e; up to %zu contacts, %llu rebuilds\n",
              n, periodic ? "periodic" : "walled", dt_fraction, out.signed_drift, out.fluctuation, out.naive_drift,
              out.naive_fluctuation, out.strain_mismatch, out.touching, static_cast<unsigned long long>(out.rebuilds));
  return out;
}

// Time step: 0.125 × the automatic one (0.1 Δt_crit). At PFC's 0.8 Δt_crit a dense packing has
// only ~5 steps per period of its stiffest contact modes, and leapfrog on a linear contact that
// opens and closes gains energy on average over the collision phase (for a single impact the
// phase-averaged e² − 1 is 4.5e-5 at 7 steps per contact duration, 1.4e-3 at 4 and 9e-3 at 3,
// growing like a high power of Δt). That is the integrator, not a force-law error: the measured
// drift over 10^4 steps is 4e-2 at 1.0×, 1e-3 at 0.5×, 1–2e-4 at 0.25× (there dominated by the
// O((ω Δt)²) change of the shadow-energy offset as the energy spreads into the contact
// vibrations) and 2–5e-5 at 0.125× (DISABLED_TimeStepScan reproduces this). 0.125× leaves a
// 20× margin below the 1e-3 limit while any non-conservative force term (a damping or friction
// leak, a wrong sign in the wall force, an asymmetric pair force) shows up at O(1) × the
// fraction of energy it touches.
constexpr double kDtFraction = 0.125;

TEST(verificationEnergyConservation, WalledDensePacking) {
  const EnergyRun r = run_energy(false, 21, kDtFraction);
  EXPECT_GT(r.touching, 500u) << "packing is not dense";
  EXPECT_LT(r.drift, 1e-3);
}

TEST(verificationEnergyConservation, PeriodicDensePacking) {
  const EnergyRun r = run_energy(true, 22, kDtFraction);
  EXPECT_GT(r.touching, 500u) << "packing is not dense";
  EXPECT_LT(r.drift, 1e-3);
}

// Diagnostic, not run by default: drift against the time step (numbers quoted above).
TEST(verificationEnergyConservation, DISABLED_TimeStepScan) {
  for (double f : {1.0, 0.5, 0.25, 0.125}) run_energy(false, 21, f);
  for (double f : {1.0, 0.5, 0.25, 0.125}) run_energy(true, 22, f);
}

}  // namespace
