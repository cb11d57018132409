// A bonded chain as a cantilever (docs/model.md §2.2–2.3): N equal balls on the x axis, spaced
// L = 2R + g with a small gap g so that only the bonds act (the linear contacts stay open), ball 0
// clamped (fixed velocity and spin, both zero), loaded transversely (−y) and cycled with local
// damping α = 0.7 to static equilibrium.
//
// Exact discrete answer. Each ball is rigid; joint j (between balls j−1 and j, at the contact
// point x_c,j = (j − ½) L) is a bending spring k̄_n Ī and a shear spring k̄_s Ā. Statics of the
// part outboard of joint j gives its shear V_j = Σ_{i≥j} W_i and moment about x_c,j,
// M_j = Σ_{i≥j} W_i (x_i − x_c,j). So joint j turns by Δφ_j = M_j/(k̄_n Ī) and slides by
// δ_j = V_j/(k̄_s Ā), and ball i deflects by
//   w_i = Σ_{j≤i} [ Δφ_j (x_i − x_c,j) + δ_j ]          (small deflection, linear).
// The bond state itself must carry |F̄_s,j| = V_j and |M̄_b,j| = M_j (statics, stiffness-free).
// Tolerance 1e-6 relative: geometric nonlinearity is O(slope²) ≈ 1e-8 here (tip slope ≤ 1e-4),
// and the damped run is cycled until the tip deflection changes by < 1e-7 per 2000 cycles
// (measured agreement: a few 1e-9).
//
// Continuum answer. The chain is a Timoshenko beam of length ℓ = (N−1) L with EI = k̄_n Ī L
// and GA = k̄_s Ā L (one joint per length L):
//  * tip load P: w = P ℓ³/(3 EI) + P ℓ/(GA). The discrete bending sum is L² Σ (k + ½)² =
//    L² (n³/3 − n/12) (n = N−1), a midpoint rule, so discrete/continuum − 1 = −1/(4n²) on the
//    bending part (−0.31 % for N = 10) and 0 on the shear part. Tolerance 1/(2n²).
//  * uniform gravity, W = m g per free ball, q = W/L: w = q ℓ⁴/(8 EI) + q ℓ²/(2 GA). The loads are
//    lumped at the ball centres and the joints sit at the left ends of their load segments, so
//    the discrete bending sum is (n⁴/4 + n³/3 − n/12)/(n⁴/4): discrete/continuum − 1 ≈ 4/(3n)
//    (+14.7 % for N = 10; first-order in 1/N). Tolerance: within [0, 1.5/n].
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "bond_helpers.h"
#include "engine/Simulation.h"
#include "specimen/BondInstaller.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using namespace dembreak::verification;

constexpr int kN = 10;
constexpr double kR = 1e-3, kGap = 1e-5, kL = 2.0 * kR + kGap;
constexpr double kCement = 20e9, kKappa = 5.0, kLambda = 1.0;

/// Deflections (positive down) of balls 0..N−1 of the rigid-ball/spring chain under loads W_i.
std::vector<double> discrete_deflection(const std::vector<double>& w_load, const BondConstants& bc) {
  const int n = static_cast<int>(w_load.size());
  std::vector<double> dphi(n, 0.0), slide(n, 0.0), defl(n, 0.0);
  for (int j = 1; j < n; ++j) {
    const double xc = (j - 0.5) * kL;
    double v = 0.0, m = 0.0;
    for (int i = j; i < n; ++i) {
      v += w_load[i];
      m += w_load[i] * (i * kL - xc);
    }
    dphi[j] = m / (bc.kn * bc.inertia);
    slide[j] = v / (bc.ks * bc.area);
  }
  for (int i = 1; i < n; ++i)
    for (int j = 1; j <= i; ++j) defl[i] += dphi[j] * (i * kL - (j - 0.5) * kL) + slide[j];
  return defl;
}

struct Chain {
  Simulation sim;
  BondConstants bc = BondConstants::of(kR, kR, kLambda, kCement, kKappa);
  std::vector<double> y0;  // initial y by id
};

void build_chain(Chain& c) {
  Simulation& sim = c.sim;
  sim.integration.local_damping = 0.7;
  sim.domain.lo = Vec3{-0.1, -0.1, -0.1};
  sim.domain.hi = Vec3{0.1, 0.1, 0.1};
  ParticleInit p;
  p.radius = kR;
  p.density = 2650.0;
  for (int i = 0; i < kN; ++i) {
    p.position = Vec3{i * kL, 0.0, 0.0};
    p.flags = i == 0 ? static_cast<std::uint8_t>(ParticleFlag::fixed_velocity) : std::uint8_t{0};
    sim.particles.add(p);
    c.y0.push_back(0.0);
  }
  BondSettings bs = constant_bond(kCement, kKappa, kLambda, 1e15, 1e15);
  bs.gap_tolerance = 2.0 * kGap;
  Random rng(5);
  const BondInstallReport rep = install_bonds(sim, bs, rng);
  EXPECT_EQ(rep.installed, static_cast<std::size_t>(kN - 1));
  // Link the new bonds to the contact list before estimating Δt: update_time_step() right after
  // install_bonds() does not see them (see test_parallel_bond_timestep.cpp), and the bonds
  // dominate the stiffness here, so that Δt would be unstable.
  sim.refresh_neighbors();
  sim.update_time_step();
}

/// Cycles in blocks until the tip deflection changes by < 1e-7 relative over a block (and at
/// least 20 blocks); returns the cycles run.
std::uint64_t cycle_to_equilibrium(Simulation& sim, std::uint64_t block, std::uint64_t max_cycles) {
  const std::uint64_t tip = kN - 1;
  double last = 0.0;
  std::uint64_t run = 0;
  int quiet = 0;
  while (run < max_cycles) {
    sim.cycle(block);
    run += block;
    const double y = position_of(sim, tip).y;
    quiet = (std::abs(y - last) < 1e-7 * std::abs(y)) ? quiet + 1 : 0;
    last = y;
    if (quiet >= 3 && run >= 20 * block) break;
  }
  return run;
}

/// Deflection profile, bond loads against statics, linear contacts open.
void check_chain(const Chain& c, const std::vector<double>& loads, const char* label, double continuum,
                 double cont_lo, double cont_hi) {
  const Simulation& sim = c.sim;
  const std::vector<double> expected = discrete_deflection(loads, c.bc);
  double worst = 0.0;
  for (int i = 1; i < kN; ++i) {
    const double w = -(position_of(sim, static_cast<std::uint64_t>(i)).y - c.y0[i]);
    worst = std::max(worst, std::abs(w / expected[i] - 1.0));
  }
  const double w_tip = -(position_of(sim, kN - 1).y - c.y0[kN - 1]);
  // Bond loads against statics (joint j joins ids j−1 and j).
  double worst_v = 0.0, worst_m = 0.0;
  for (const ParallelBond& b : sim.bonds.records()) {
    ASSERT_EQ(b.state, BondState::intact);
    const int j = static_cast<int>(b.id_b);
    ASSERT_EQ(b.id_a + 1, b.id_b);
    double v = 0.0, m = 0.0;
    for (int i = j; i < kN; ++i) {
      v += loads[i];
      m += loads[i] * (i * kL - (j - 0.5) * kL);
    }
    worst_v = std::max(worst_v, std::abs(norm(b.fs) / v - 1.0));
    worst_m = std::max(worst_m, std::abs(norm(b.mb) / m - 1.0));
  }
  EXPECT_EQ(sim.contacts.touching_count(), 0u) << "a linear contact closed";
  const double slope = 1.5 * w_tip / ((kN - 1) * kL);
  std::printf("  %s: tip deflection %.6e m; exact discrete %.6e m (worst ball %.2e rel); continuum %.6e m "
              "(ratio %.4f, allowed [%.4f, %.4f]); bond |Fs| vs statics %.1e, |Mb| %.1e; tip slope ~%.1e\n",
              label, w_tip, expected[kN - 1], worst, continuum, w_tip / continuum, cont_lo, cont_hi, worst_v, worst_m,
              slope);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_v, 1e-6);
  EXPECT_LT(worst_m, 1e-6);
  EXPECT_GE(w_tip / continuum, cont_lo);
  EXPECT_LE(w_tip / continuum, cont_hi);
}

TEST(verificationParallelBondCantilever, UniformGravityLoad) {
  const SingleThread one_thread;
  Chain c;
  c.sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  c.sim.contact_law.linear.modulus = 7e9;
  build_chain(c);
  const double g = 100.0;
  c.sim.integration.gravity = Vec3{0.0, -g, 0.0};
  const std::uint64_t cycles = cycle_to_equilibrium(c.sim, 2000, 400000);
  const double w = ball_mass(kR, 2650.0) * g;
  std::vector<double> loads(kN, w);
  loads[0] = 0.0;  // the clamped ball's weight goes to the support
  const int n = kN - 1;
  const double ell = n * kL, q = w / kL, ei = c.bc.kn * c.bc.inertia * kL, ga = c.bc.ks * c.bc.area * kL;
  const double continuum = q * std::pow(ell, 4) / (8.0 * ei) + q * ell * ell / (2.0 * ga);
  std::printf("  %llu cycles, dt %.3e s\n", static_cast<unsigned long long>(cycles), c.sim.dt);
  check_chain(c, loads, "uniform gravity", continuum, 1.0, 1.0 + 1.5 / n);
}

// Tip load: a frictionless wall (normal −y) bounded to a small square over the tip ball presses on
// it with K_w (u0 − w); the load P is read back as the wall's normal force. Only the tip is
// loaded, through its centre (no friction, so no moment).
TEST(verificationParallelBondCantilever, TipLoadThroughWall) {
  const SingleThread one_thread;
  Chain c;
  c.sim.contact_law.linear.convention = StiffnessConvention::constant;
  c.sim.contact_law.linear.kn = 1e4;  // ~ the tip stiffness 3EI/ℓ³ ≈ 8e3 N/m, so P is well resolved
  c.sim.contact_law.linear.ks = 2e3;
  build_chain(c);
  const double u0 = 2e-6;
  Wall wall("press", Vec3{(kN - 1) * kL, kR - u0, 0.0}, Vec3{0.0, -1.0, 0.0});
  wall.friction = 0.0;
  wall.half_extent = std::array<double, 2>{0.5 * kR, 0.5 * kR};
  c.sim.walls.push_back(wall);
  c.sim.request_rebuild();
  const std::uint64_t cycles = cycle_to_equilibrium(c.sim, 2000, 400000);
  const double p = c.sim.walls[0].normal_force;
  ASSERT_GT(p, 0.0);
  EXPECT_EQ(c.sim.walls[0].touching, 1u) << "the wall must load the tip ball only";
  std::vector<double> loads(kN, 0.0);
  loads[kN - 1] = p;
  const int n = kN - 1;
  const double ell = n * kL, ei = c.bc.kn * c.bc.inertia * kL, ga = c.bc.ks * c.bc.area * kL;
  const double continuum = p * ell * ell * ell / (3.0 * ei) + p * ell / ga;
  const double tol = 1.0 / (2.0 * n * n);
  std::printf("  %llu cycles, dt %.3e s, P = %.6e N\n", static_cast<unsigned long long>(cycles), c.sim.dt, p);
  check_chain(c, loads, "tip load", continuum, 1.0 - tol, 1.0 + tol);
}

}  // namespace
