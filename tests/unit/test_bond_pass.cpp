// Unit tests of the force loop's vectorised bond pass (engine/ForceLoop.h) against the scalar
// update of one ParallelBond (bond/ParallelBond.h, docs/model.md §2.3–2.4), and of the two
// forms of the magnitude restoration (contact/ShearRotation.h).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "bond/BondStore.h"
#include "contact/ShearRotation.h"
#include "core/Random.h"
#include "engine/ForceLoop.h"

namespace {

using dembreak::BondState;
using dembreak::BondStore;
using dembreak::ParallelBond;
using dembreak::Random;
using dembreak::Vec3;
namespace fl = dembreak::force_loop;

Vec3 unit_vector(Random& rng) {
  const Vec3 v{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0) + 2.0};
  return v / norm(v);
}

Vec3 tangent(Random& rng, const Vec3& n, double magnitude) {
  Vec3 t = Vec3{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
  t -= dot(t, n) * n;
  return t * (magnitude / norm(t));
}

// The relative difference allowed between the two compilations of the same formulas: the pass is
// built apart (engine/BondPass.cpp, no trapping math), so its FMA contractions may differ from the
// scalar reference's; a few roundings in a dozen operations.
constexpr double kRel = 1e-12;

void expect_close(double actual, double expected, double scale, const char* what, int m) {
  EXPECT_NEAR(actual, expected, kRel * scale) << what << " of bond " << m;
}

void expect_close(const Vec3& actual, const Vec3& expected, double scale, const char* what, int m) {
  for (int c = 0; c < 3; ++c) expect_close(actual[c], expected[c], scale, what, m);
}

struct Case {
  BondStore store;
  std::unique_ptr<fl::ChunkScratch> s = std::make_unique<fl::ChunkScratch>();
  std::vector<ParallelBond> reference;  // the bonds before the update
  double h = 1e-7, beta = 1.0;
};

// `count` loaded bonds with random state, kinematics of one step, strengths such that some fail.
Case make_case(int count, std::uint64_t seed) {
  Random rng(seed);
  Case c;
  for (int m = 0; m < count; ++m) {
    ParallelBond b;
    b.id_a = static_cast<std::uint64_t>(2 * m);
    b.id_b = b.id_a + 1;
    b.radius = rng.uniform(0.5e-4, 1.5e-4);
    b.kn = rng.uniform(1e13, 1e14);
    b.ks = b.kn / rng.uniform(1.0, 5.0);
    b.stiffness_scale = m % 5 == 0 ? 0.1 : 1.0;
    b.tensile_strength = rng.uniform(2e6, 2e7);
    b.cohesion = rng.uniform(2e6, 2e7);
    b.tan_friction = m % 3 == 0 ? 0.0 : rng.uniform(0.0, 1.0);
    const double area = b.area();
    b.normal = unit_vector(rng);
    b.fn = rng.uniform(-0.8, 1.0) * b.tensile_strength * area;
    // Some bonds start with no shear force or bending moment (the first cycle after installation).
    b.fs = m % 7 == 0 ? Vec3{} : tangent(rng, b.normal, rng.uniform(0.0, 0.6) * b.cohesion * area);
    b.mt = rng.uniform(-0.2, 0.2) * b.cohesion * area * b.radius;
    b.mb = m % 11 == 0 ? Vec3{} : tangent(rng, b.normal, rng.uniform(0.0, 0.3) * b.tensile_strength * area * b.radius);
    c.store.push_back(b);
    c.reference.push_back(b);
    // Kinematics of the contact pass: the normal tilts a little, spin and relative motion.
    const Vec3 tilt = tangent(rng, b.normal, rng.uniform(0.0, 1e-3));
    const Vec3 n = (b.normal + tilt) / norm(b.normal + tilt);
    const Vec3 vs = tangent(rng, n, rng.uniform(0.0, 0.05));
    fl::ChunkScratch& s = *c.s;
    const auto k = static_cast<std::size_t>(m);
    s.nx[k] = n.x, s.ny[k] = n.y, s.nz[k] = n.z;
    s.vsx[k] = vs.x, s.vsy[k] = vs.y, s.vsz[k] = vs.z;
    s.vn[k] = rng.uniform(-0.05, 0.05);
    s.spin[k] = rng.uniform(-1.0, 1.0) * c.h;
    s.arm_a[k] = rng.uniform(1e-4, 2e-4);
    s.arm_b[k] = rng.uniform(1e-4, 2e-4);
    s.dwx[k] = rng.uniform(-50.0, 50.0), s.dwy[k] = rng.uniform(-50.0, 50.0), s.dwz[k] = rng.uniform(-50.0, 50.0);
  }
  return c;
}

fl::BondColumns columns(BondStore& b) {
  return {b.fn.data(),     b.fs.data(),     b.mt.data(),     b.mb.data(),
          b.normal.data(), b.radius.data(), b.kn.data(),     b.ks.data(),
          b.stiffness_scale.data(), b.tensile_strength.data(), b.cohesion.data(), b.tan_friction.data()};
}

TEST(unitBondPass, MatchesTheScalarUpdateOfEachBond) {
  constexpr int count = 200;  // several vector widths and a remainder
  Case c = make_case(count, 17);
  auto t = std::make_unique<fl::BondScratch>();
  for (int m = 0; m < count; ++m) t->k[m] = m, t->index[m] = m;
  const std::int64_t failures = fl::bond_pass<true>(columns(c.store), *c.s, *t, count, 0, c.h, c.beta);
  int failed = 0;
  for (int m = 0; m < count; ++m) {
    const fl::ChunkScratch& s = *c.s;
    ParallelBond b = c.reference[static_cast<std::size_t>(m)];
    const Vec3 n{s.nx[m], s.ny[m], s.nz[m]};
    const Vec3 vs{s.vsx[m], s.vsy[m], s.vsz[m]};
    const Vec3 dw{s.dwx[m], s.dwy[m], s.dwz[m]};
    dembreak::BondStresses stresses;
    const BondState expected =
        update_parallel_bond(b, n, s.spin[m] * n, s.vn[m] * c.h, vs * c.h, dw * c.h, c.beta, stresses);
    EXPECT_EQ(static_cast<BondState>(t->failure[m]), expected) << "bond " << m;
    failed += expected != BondState::intact;
    const ParallelBond got = c.store.bond(static_cast<std::size_t>(m));
    const double force = b.tensile_strength * b.area(), moment = force * b.radius;
    expect_close(got.fn, b.fn, force, "F̄_n", m);
    expect_close(got.fs, b.fs, force, "F̄_s", m);
    expect_close(got.mt, b.mt, moment, "M̄_t", m);
    expect_close(got.mb, b.mb, moment, "M̄_b", m);
    expect_close(got.normal, n, 1.0, "normal", m);
    // What the bond exerts: F̄_n n + F̄_s on B; on A −M̄ − arm_A n × F̄_s, on B M̄ − arm_B n × F̄_s.
    const Vec3 moment_b = b.mt * n + b.mb;
    const Vec3 nxfs = cross(n, b.fs);
    expect_close(Vec3{t->fx[m], t->fy[m], t->fz[m]}, b.fn * n + b.fs, force, "force on B", m);
    expect_close(t->fn[m], b.fn, force, "F̄_n", m);
    expect_close(Vec3{t->tax[m], t->tay[m], t->taz[m]}, -moment_b - s.arm_a[m] * nxfs, moment, "moment on A", m);
    expect_close(Vec3{t->tbx[m], t->tby[m], t->tbz[m]}, moment_b - s.arm_b[m] * nxfs, moment, "moment on B", m);
  }
  // The case exercises both outcomes, and the pass reports that some bond failed.
  EXPECT_GT(failed, 10);
  EXPECT_LT(failed, count - 10);
  EXPECT_NE(failures, 0);
}

TEST(unitBondPass, IndexedAndConsecutiveFormsAgreeBitForBit) {
  // A chunk whose bonds are not consecutive in the store (a bond broke since the rebuild) takes
  // the indexed form; on the same bonds both forms must give the same bits.
  constexpr int count = 77;
  Case consecutive = make_case(count, 5), indexed = make_case(count, 5);
  auto tc = std::make_unique<fl::BondScratch>(), ti = std::make_unique<fl::BondScratch>();
  for (int m = 0; m < count; ++m) tc->k[m] = ti->k[m] = m, tc->index[m] = ti->index[m] = m;
  fl::bond_pass<true>(columns(consecutive.store), *consecutive.s, *tc, count, 0, consecutive.h, consecutive.beta);
  fl::bond_pass<false>(columns(indexed.store), *indexed.s, *ti, count, 0, indexed.h, indexed.beta);
  for (std::size_t m = 0; m < count; ++m) {
    const ParallelBond a = consecutive.store.bond(m), b = indexed.store.bond(m);
    EXPECT_EQ(a.fn, b.fn);
    EXPECT_EQ(a.mt, b.mt);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(a.fs[c], b.fs[c]);
      EXPECT_EQ(a.mb[c], b.mb[c]);
      EXPECT_EQ(a.normal[c], b.normal[c]);
    }
    EXPECT_EQ(tc->failure[m], ti->failure[m]);
    EXPECT_EQ(tc->tax[m], ti->tax[m]);
    EXPECT_EQ(tc->tbz[m], ti->tbz[m]);
    EXPECT_EQ(tc->fx[m], ti->fx[m]);
  }
}

TEST(unitBondPass, SelectedRotationEqualsTheBranchingOne) {
  // rotate_into_plane_selected is the straight-line form of rotate_into_plane: the same value
  // for a zero vector, a vector turned into a zero one, the series and the square-root branch.
  Random rng(3);
  const Vec3 n_old{0.0, 0.0, 1.0};
  const std::vector<std::pair<Vec3, Vec3>> cases = {
      {Vec3{}, Vec3{0.0, 0.01, 1.0}},                 // nothing stored
      {Vec3{1.0, 0.0, 0.0}, Vec3{1.0, 0.0, 0.0}},     // the new normal along the stored vector
      {Vec3{0.3, -0.2, 0.0}, Vec3{1e-5, 2e-5, 1.0}},  // a small tilt: the series
      {Vec3{0.3, -0.2, 0.0}, Vec3{0.2, 0.1, 1.0}},    // a large tilt: the square root
  };
  for (const auto& [v, n] : cases) {
    const Vec3 nn = n / norm(n);
    const Vec3 a = dembreak::rotate_into_plane(v, n_old, nn, Vec3{});
    const Vec3 b = dembreak::rotate_into_plane_selected(v, n_old, nn, Vec3{});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-15) << "component " << c;
  }
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 v = tangent(rng, n_old, rng.uniform(0.0, 10.0));
    const Vec3 nn = unit_vector(rng);
    const Vec3 spin{rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3)};
    const Vec3 a = dembreak::rotate_into_plane(v, n_old, nn, spin);
    const Vec3 b = dembreak::rotate_into_plane_selected(v, n_old, nn, spin);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-14 * norm(v));
  }
}

}  // namespace
