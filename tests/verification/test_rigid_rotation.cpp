// Objectivity of the incremental shear force (docs/model.md §1.1 step 1): a touching pair carrying
// a shear force is turned as a rigid body, v_i = Ω × (x_i − c), ω_i = Ω. The relative contact
// velocity is then zero, so the shear force must only turn with the pair: |F_s| unchanged,
// F_s ⊥ n, and F_s = R(Ω t) F_s(0).
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/Simulation.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using dembreak::verification::unit;

/// Rodrigues rotation of v by angle about the unit axis k.
Vec3 rotate(const Vec3& v, const Vec3& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return c * v + s * cross(k, v) + (1.0 - c) * dot(k, v) * k;
}

enum class Axis { normal, perpendicular_in_plane, along_shear, oblique };

void run_rigid_rotation(Axis axis) {
  const dembreak::verification::SingleThread one_thread;
  const double r = 1e-3, rho = 2650.0, u = 2e-5;
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 1e8;
  sim.contact_law.linear.kn_over_ks = 5.0;
  sim.integration.local_damping = 0.0;
  sim.integration.fixed_timestep = 1e-6;
  sim.domain.lo = Vec3{-1, -1, -1};
  sim.domain.hi = Vec3{1, 1, 1};
  ParticleInit p;
  p.radius = r;
  p.density = rho;
  p.friction = 1.0;
  p.flags = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
  p.position = Vec3{-(r - 0.5 * u), 0, 0};
  sim.particles.add(p);
  p.position = Vec3{r - 0.5 * u, 0, 0};
  sim.particles.add(p);

  // Build a shear force: B slides tangentially by 1e-5 m in 20 steps (|F_s| ≈ 0.45 N against
  // μ F_n ≈ 4 N, so no slip), then one still step rotates it into the final contact plane.
  sim.particles.velocity[1] = Vec3{0, 0.5, 0.25};
  sim.cycle(20);
  sim.particles.velocity[1] = Vec3{};
  sim.cycle_once();
  ASSERT_EQ(sim.contacts.size(), 1u);
  const Vec3 fs0 = sim.contacts.shear_force[0];
  // The last cycle left the balls where it found them (both at rest): its normal, A → B.
  const Vec3 n_start =
      unit(sim.particles.position[sim.contacts.b[0]] - sim.particles.position[sim.contacts.a[0]]);
  const double fn0 = dot(sim.contacts.force_on_b[0], n_start);
  ASSERT_GT(norm(fs0), 0.4);
  ASSERT_FALSE(sim.contacts.state[0] & bits(ContactState::sliding));

  // Slots may be re-sorted by rebuilds: address the balls by id.
  auto slot_of = [&](std::uint64_t id) { return sim.particles.id[0] == id ? 0u : 1u; };
  const Vec3 x0[2] = {sim.particles.position[slot_of(0)], sim.particles.position[slot_of(1)]};
  const Vec3 c = 0.5 * (x0[0] + x0[1]);
  const Vec3 n0 = unit(x0[1] - x0[0]);

  Vec3 k;
  switch (axis) {
    case Axis::normal: k = n0; break;
    case Axis::perpendicular_in_plane: k = unit(cross(n0, fs0)); break;  // F_s turns within the rotation plane
    case Axis::along_shear: k = unit(fs0); break;                        // F_s is the rotation axis
    case Axis::oblique: k = unit(Vec3{1, 1, 1}); break;
  }
  const int steps = 2000;  // a quarter turn
  const double total = 0.5 * std::numbers::pi;
  const double theta = total / steps;
  const Vec3 omega = (theta / sim.dt) * k;

  double max_mag_err = 0.0, max_normal_part = 0.0;
  Vec3 n_last{};
  for (int j = 0; j <= steps; ++j) {
    // Exact rigid positions at angle jθ (overwriting the integrator's chord step, which would
    // open the contact by O(θ²) per step), with the rigid-body velocity field at those positions.
    // The velocities seen by cycle j are the mid-step values that carried the pair from angle
    // (j−1)θ to jθ (docs/model.md §0.3), so cycle 0, at the start position, sees the pair at rest.
    const Vec3 w = j == 0 ? Vec3{} : omega;
    for (std::uint64_t id = 0; id < 2; ++id) {
      const std::uint32_t s = slot_of(id);
      const Vec3 xj = c + rotate(x0[id] - c, k, j * theta);
      sim.particles.position[s] = xj;
      sim.particles.velocity[s] = cross(w, xj - c);
      sim.particles.angular_velocity[s] = w;
    }
    n_last = unit(sim.particles.position[slot_of(1)] - sim.particles.position[slot_of(0)]);
    sim.cycle_once();
    ASSERT_EQ(sim.contacts.size(), 1u);
    const Vec3& fs = sim.contacts.shear_force[0];
    max_mag_err = std::max(max_mag_err, std::abs(norm(fs) / norm(fs0) - 1.0));
    max_normal_part = std::max(max_normal_part, std::abs(dot(fs, n_last)) / norm(fs));
  }
  const Vec3 fs = sim.contacts.shear_force[0];
  const Vec3 expected = rotate(fs0, k, total);
  const double dir_err = norm(fs - expected) / norm(fs0);
  const double fn = dot(sim.contacts.force_on_b[0], n_last);
  // Prescribed algorithm (docs/model.md §1.1): F + a × F is a first-order rotation that stretches
  // the part of F_s normal to the tilt axis a by 1 + |a|²/2 and leaves the part along a alone;
  // re-normalising the whole vector then skews its direction by |a|²/2 · sinβ cosβ per step
  // (β: angle between F_s and a). In a rigid rotation a ∥ Ω_⊥ and β are fixed in the body, so the
  // skew adds up coherently to N |a|²/2 sinβ cosβ = O(Δt): first-order accurate, exact |F_s|.
  const Vec3 k_perp = k - dot(k, n0) * n0;
  const double tilt = theta * norm(k_perp);
  const double sin_cos =
      norm(k_perp) > 0.0 ? std::abs(dot(unit(k_perp), fs0) * dot(unit(cross(n0, k_perp)), fs0)) / norm2(fs0) : 0.0;
  const double skew_predicted = steps * 0.5 * tilt * tilt * sin_cos;
  std::printf("  predicted skew %.3e,", skew_predicted);
  std::printf("  |F_s| %.6f N, max | |F_s|/|F_s0| - 1 | %.2e, max |F_s.n|/|F_s| %.2e, |F_s - R F_s0|/|F_s0| %.2e, "
              "F_n/F_n0 - 1 %.2e, rebuilds %llu\n",
              norm(fs), max_mag_err, max_normal_part, dir_err, fn / fn0 - 1.0,
              static_cast<unsigned long long>(sim.counters.rebuilds));
  // 1e-9: V = 0 up to rounding, and the rotation restores |F_s|: only ~1e-16 per step accumulates.
  EXPECT_LT(max_mag_err, 1e-9);
  // 1e-9: the rotated force is projected onto the current plane every step (rounding only).
  EXPECT_LT(max_normal_part, 1e-9);
  // Direction: the skew predicted above, to 5 % (the estimate drops O(θ³) terms), plus 1e-6 for
  // the θ³/3-per-step lag of the first-order spin rotation (N θ³/3 ≈ 3e-7 about the normal). A
  // missing or wrong-signed spin or tilt term would be off by O(1).
  EXPECT_NEAR(dir_err, skew_predicted, 0.05 * skew_predicted + 1e-6);
  // The overlap is kept exact, so the normal force must not change (rounding of the positions).
  EXPECT_NEAR(fn / fn0, 1.0, 1e-9);
  EXPECT_FALSE(sim.contacts.state[0] & bits(ContactState::sliding));
  // Turning about the line of centres leaves the centres in place; every other axis moves them
  // by ~R, so the history must also survive neighbour rebuilds.
  if (axis != Axis::normal) {
    EXPECT_GT(sim.counters.rebuilds, 1u) << "the quarter turn should force neighbour rebuilds";
  }
}

TEST(verificationRigidRotation, AboutContactNormal) { run_rigid_rotation(Axis::normal); }
TEST(verificationRigidRotation, NormalToContactShearInPlane) { run_rigid_rotation(Axis::perpendicular_in_plane); }
TEST(verificationRigidRotation, NormalToContactAlongShear) { run_rigid_rotation(Axis::along_shear); }
TEST(verificationRigidRotation, Oblique) { run_rigid_rotation(Axis::oblique); }

}  // namespace
