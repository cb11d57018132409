// Objectivity of the incremental parallel bond (docs/model.md §2.3 step 1, §1.1 step 1): a bonded
// pair carrying all four loads (F̄_n, F̄_s, M̄_t, M̄_b) is moved as a rigid body.
//  * Rigid rotation, v_i = Ω × (x_i − c), ω_i = Ω: the relative contact velocity and the relative
//    rotation are zero, so no increment is added; F̄_s and M̄_b are only turned into the new
//    contact plane and renormalised. |F̄_s|, |M̄_b|, F̄_n and M̄_t must be unchanged and F̄_s, M̄_b
//    stay ⊥ n (1e-9: rounding only, ~1e-16 per step over 2000 steps), and F̄_s, M̄_b must follow
//    the rotation, F̄_s ≈ R(Ω t) F̄_s(0), up to the predicted first-order skew of the prescribed
//    rotation (see test_rigid_rotation.cpp; ≤ N |a|²/4 with |a| the tilt of the normal per step).
//  * Rigid translation: nothing changes (1e-12), across neighbour rebuilds.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "bond_helpers.h"
#include "engine/Simulation.h"
#include "specimen/BondInstaller.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using namespace dembreak::verification;

constexpr double kR = 1e-3;
constexpr double kCement = 20e9;
constexpr double kKappa = 5.0;
constexpr double kLambda = 0.6;
const Vec3 kNormal = unit(Vec3{1.0, 0.2, 0.1});

/// A bonded pair (both balls with fixed velocity) loaded in tension, shear, twist and bending,
/// then held still for one step so that the stored vectors lie in the final contact plane.
Simulation loaded_pair() {
  Simulation sim;
  PairSpec ps;
  ps.radius = kR;
  ps.normal = kNormal;
  EXPECT_EQ(build_bonded_pair(sim, ps, constant_bond(kCement, kKappa, kLambda, 1e15, 1e15)).installed, 1u);
  const double h = 100 * sim.integration.fixed_timestep;
  const Vec3 t = perpendicular(kNormal), b = cross(kNormal, t);
  // ΔU_n = 1e-7, ΔU_s = 1e-7 along t, twist 1e-4 rad, bending 1e-4 rad about b + t/2 (so that
  // M̄_b is not parallel to F̄_s, nor perpendicular).
  velocity_of(sim, 1) = (1e-7 / h) * kNormal + (1e-7 / h) * t;
  const Vec3 wb = (0.5e-4 / h) * unit(b + 0.5 * t), wt = (0.5e-4 / h) * kNormal;
  spin_of(sim, 0) = wb + wt;
  spin_of(sim, 1) = -(wb + wt);
  sim.cycle(100);
  velocity_of(sim, 1) = Vec3{};
  spin_of(sim, 0) = Vec3{};
  spin_of(sim, 1) = Vec3{};
  sim.cycle_once();
  return sim;
}

enum class Axis { normal, perpendicular, oblique };

void run_rigid_rotation(Axis axis, double magnitude_tol = 1e-9) {
  const SingleThread one_thread;
  Simulation sim = loaded_pair();
  ASSERT_EQ(sim.bonds.bond(0).state, BondState::intact);
  const ParallelBond b0 = sim.bonds.bond(0);
  ASSERT_GT(norm(b0.fs), 0.0);
  ASSERT_GT(norm(b0.mb), 0.0);
  ASSERT_LT(b0.fn, 0.0);
  ASSERT_NE(b0.mt, 0.0);
  const double f0 = norm(sim.contacts.force_on_b[0]);
  const Vec3 x0[2] = {position_of(sim, 0), position_of(sim, 1)};
  const Vec3 c = 0.5 * (x0[0] + x0[1]);
  const Vec3 n0 = unit(x0[1] - x0[0]);
  Vec3 k;
  switch (axis) {
    case Axis::normal: k = n0; break;
    case Axis::perpendicular: k = unit(cross(n0, b0.fs)); break;
    case Axis::oblique: k = unit(Vec3{1, -1, 1}); break;
  }
  const int steps = 2000;
  const double total = 0.5 * std::numbers::pi, theta = total / steps;
  const Vec3 omega = (theta / sim.dt) * k;
  double err_fs = 0, err_mb = 0, err_fn = 0, err_mt = 0, err_f = 0, normal_part = 0;
  for (int j = 0; j <= steps; ++j) {
    // Exact rigid positions at angle jθ; cycle j sees the mid-step velocities that carried the
    // pair from (j−1)θ to jθ (cycle 0 sees it at rest).
    const Vec3 w = j == 0 ? Vec3{} : omega;
    for (std::uint64_t id = 0; id < 2; ++id) {
      const std::uint32_t s = slot_of(sim, id);
      const Vec3 xj = c + rotate_about(x0[id] - c, k, j * theta);
      sim.particles.position[s] = xj;
      sim.particles.velocity[s] = cross(w, xj - c);
      sim.particles.angular_velocity[s] = w;
    }
    const Vec3 n = normal_between(sim, 0, 1);
    sim.cycle_once();
    ASSERT_EQ(sim.bonds.bond(0).state, BondState::intact);
    const ParallelBond& b = sim.bonds.bond(0);
    err_fs = std::max(err_fs, std::abs(norm(b.fs) / norm(b0.fs) - 1.0));
    err_mb = std::max(err_mb, std::abs(norm(b.mb) / norm(b0.mb) - 1.0));
    err_fn = std::max(err_fn, std::abs(b.fn / b0.fn - 1.0));
    err_mt = std::max(err_mt, std::abs(b.mt / b0.mt - 1.0));
    err_f = std::max(err_f, std::abs(norm(sim.contacts.force_on_b[0]) / f0 - 1.0));
    normal_part = std::max(normal_part, std::max(std::abs(dot(b.fs, n)) / norm(b.fs), std::abs(dot(b.mb, n)) / norm(b.mb)));
  }
  const ParallelBond& b = sim.bonds.bond(0);
  const double dir_fs = norm(b.fs - rotate_about(b0.fs, k, total)) / norm(b0.fs);
  const double dir_mb = norm(b.mb - rotate_about(b0.mb, k, total)) / norm(b0.mb);
  const Vec3 k_perp = k - dot(k, n0) * n0;
  const double tilt = theta * norm(k_perp);
  // First-order skew of the prescribed rotation (as derived in test_rigid_rotation.cpp):
  // N |a|²/2 · sinβ cosβ, β the angle between the stored vector and the tilt axis a ∥ k_⊥.
  auto skew = [&](const Vec3& v) {
    if (norm(k_perp) == 0.0) return 0.0;
    const Vec3 a = unit(k_perp), a2 = unit(cross(n0, k_perp));
    return steps * 0.5 * tilt * tilt * std::abs(dot(a, v) * dot(a2, v)) / norm2(v);
  };
  const double skew_fs = skew(b0.fs), skew_mb = skew(b0.mb);
  const double skew_bound = steps * 0.25 * tilt * tilt;
  std::printf("  max rel change: |Fs| %.1e, |Mb| %.1e, Fn %.1e, Mt %.1e, |F on B| %.1e; max normal part %.1e; "
              "direction error Fs %.2e (predicted %.2e), Mb %.2e (predicted %.2e), bound %.2e; rebuilds %llu\n",
              err_fs, err_mb, err_fn, err_mt, err_f, normal_part, dir_fs, skew_fs, dir_mb, skew_mb, skew_bound,
              static_cast<unsigned long long>(sim.counters.rebuilds));
  EXPECT_LT(err_fs, magnitude_tol);
  EXPECT_LT(err_mb, magnitude_tol);
  EXPECT_LT(err_fn, 1e-9);
  EXPECT_LT(err_mt, 1e-9);
  EXPECT_LT(err_f, 1e-9);
  EXPECT_LT(normal_part, 1e-9);
  // 5 % of the prediction (it drops O(θ³) terms) plus 1e-6 for the θ³/3-per-step lag of the
  // first-order spin rotation; a missing or wrong-signed rotation term would be O(1).
  EXPECT_NEAR(dir_fs, skew_fs, 0.05 * skew_fs + 1e-6);
  EXPECT_NEAR(dir_mb, skew_mb, 0.05 * skew_mb + 1e-6);
  EXPECT_LE(std::max(skew_fs, skew_mb), skew_bound * (1.0 + 1e-12));
  if (axis != Axis::normal) {
    EXPECT_GT(sim.counters.rebuilds, 2u) << "the quarter turn should force neighbour rebuilds";
  }
}

TEST(verificationParallelBondRigidMotion, RotationAboutNormal) { run_rigid_rotation(Axis::normal); }
TEST(verificationParallelBondRigidMotion, RotationPerpendicularToNormal) { run_rigid_rotation(Axis::perpendicular); }
TEST(verificationParallelBondRigidMotion, RotationOblique) { run_rigid_rotation(Axis::oblique); }

// The magnitude restoration after the rotation is exact to rounding (an earlier series
// rescale used the coefficient of (1 + e)^(−1/2) and lost e²/4 per call).
TEST(verificationParallelBondRigidMotion, RotationKeepsMagnitudesToRounding) {
  // Rounding only: ~1e-16 per step over 2000 steps, measured ≤ 1e-13 with an exact rescale.
  run_rigid_rotation(Axis::perpendicular, 1e-12);
  run_rigid_rotation(Axis::oblique, 1e-12);
}

TEST(verificationParallelBondRigidMotion, Translation) {
  const SingleThread one_thread;
  Simulation sim = loaded_pair();
  const ParallelBond b0 = sim.bonds.bond(0);
  const Vec3 f0 = sim.contacts.force_on_b[0];
  const std::uint64_t rebuilds0 = sim.counters.rebuilds;
  // 30 m/s for 2000 steps of 10 ns: 0.6 mm, several neighbour rebuilds.
  const Vec3 u{18.0, -12.0, 20.8};
  velocity_of(sim, 0) = u;
  velocity_of(sim, 1) = u;
  sim.cycle(2000);
  const ParallelBond& b = sim.bonds.bond(0);
  ASSERT_EQ(b.state, BondState::intact);
  const double e_fn = std::abs(b.fn / b0.fn - 1.0), e_fs = norm(b.fs - b0.fs) / norm(b0.fs);
  const double e_mt = std::abs(b.mt / b0.mt - 1.0), e_mb = norm(b.mb - b0.mb) / norm(b0.mb);
  const double e_f = norm(sim.contacts.force_on_b[0] - f0) / norm(f0);
  std::printf("  translation: rel change Fn %.1e, Fs %.1e, Mt %.1e, Mb %.1e, F on B %.1e; rebuilds %llu\n", e_fn,
              e_fs, e_mt, e_mb, e_f, static_cast<unsigned long long>(sim.counters.rebuilds - rebuilds0));
  EXPECT_LT(e_fn, 1e-12);
  EXPECT_LT(e_fs, 1e-12);
  EXPECT_LT(e_mt, 1e-12);
  EXPECT_LT(e_mb, 1e-12);
  EXPECT_LT(e_f, 1e-12);
  EXPECT_GT(sim.counters.rebuilds - rebuilds0, 1u);
}

}  // namespace
