// Periodic cell (docs/model.md §0.3 with the minimum image): a touching pair straddling a periodic
// boundary must feel exactly the force of the same pair in the interior, F = K_n U_n n.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/Simulation.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using dembreak::verification::unit;

struct PairForces {
  Vec3 on_a, on_b;
  std::size_t touching = 0;
};

/// One cycle of a fully periodic cell [0, L)³ holding balls A at xa and B at xb.
PairForces pair_forces(const Vec3& xa, const Vec3& xb, double r) {
  const dembreak::verification::SingleThread one_thread;
  const double len = 10e-3;  // ≥ 3 (2R + skin) = 7.5 mm, the cell-list minimum
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 1e8;
  sim.integration.local_damping = 0.0;
  sim.domain.periodic = {true, true, true};
  sim.domain.lo = Vec3{0, 0, 0};
  sim.domain.hi = Vec3{len, len, len};
  ParticleInit p;
  p.radius = r;
  p.density = 2650.0;
  p.position = xa;
  sim.particles.add(p);
  p.position = xb;
  sim.particles.add(p);
  sim.cycle_once();
  PairForces out;
  for (std::size_t s = 0; s < 2; ++s) (sim.particles.id[s] == 0 ? out.on_a : out.on_b) = sim.particles.force[s];
  out.touching = sim.contacts.touching_count();
  return out;
}

void check_straddle(const Vec3& dir, const Vec3& contact_point_interior, const Vec3& contact_point_boundary,
                    const Vec3& shift_b = Vec3{}) {
  const double r = 1e-3, u = 2e-5;
  const Vec3 n = unit(dir);
  const double arm = r - 0.5 * u;
  const PairForces interior = pair_forces(contact_point_interior - arm * n, contact_point_interior + arm * n, r);
  // Across the boundary: the image positions, wrapped into the cell (B optionally left outside).
  const double len = 10e-3;
  auto wrap = [&](Vec3 x) {
    for (int k = 0; k < 3; ++k) x[k] -= len * std::floor(x[k] / len);
    return x;
  };
  const PairForces across = pair_forces(wrap(contact_point_boundary - arm * n),
                                        wrap(contact_point_boundary + arm * n) + shift_b, r);
  const double kn = 2.0 * 1e8 * r;  // pfc4, equal balls: 2 E_c R
  const Vec3 expected = kn * u * n;  // force on B, pushing it away from A
  std::printf("  interior |F_B| %.9e N, across %.9e N, expected %.9e N\n", norm(interior.on_b), norm(across.on_b),
              norm(expected));
  EXPECT_EQ(interior.touching, 1u);
  EXPECT_EQ(across.touching, 1u);
  // 1e-9: coordinates near L = 10 mm carry rounding L·ε ≈ 2e-18 m against U = 2e-5 m (1e-13);
  // the margin covers the subtraction of the image shift.
  EXPECT_LT(norm(across.on_b - interior.on_b), 1e-9 * norm(expected));
  EXPECT_LT(norm(across.on_a - interior.on_a), 1e-9 * norm(expected));
  EXPECT_LT(norm(interior.on_b - expected), 1e-9 * norm(expected));
  EXPECT_LT(norm(across.on_a + across.on_b), 1e-12 * norm(expected));  // action = reaction
}

TEST(verificationPeriodicBoundary, StraddlesXFace) {
  check_straddle(Vec3{1, 0, 0}, Vec3{5e-3, 5e-3, 5e-3}, Vec3{0.0, 5e-3, 5e-3});
}

TEST(verificationPeriodicBoundary, StraddlesCornerDiagonally) {
  check_straddle(Vec3{1, -1, 1}, Vec3{5e-3, 5e-3, 5e-3}, Vec3{10e-3, 0.0, 10e-3});
}

TEST(verificationPeriodicBoundary, BallOutsideCellIsWrapped) {
  // B is placed one cell length beyond hi in y; the first rebuild wraps it back.
  check_straddle(Vec3{0, 1, 1}, Vec3{5e-3, 5e-3, 5e-3}, Vec3{3e-3, 10e-3, 0.0}, Vec3{0, 10e-3, 0});
}

}  // namespace
