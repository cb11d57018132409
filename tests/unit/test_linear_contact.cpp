// Unit tests of the linear contact law's stiffness conventions (docs/model.md §1.2) and of the
// shear update helpers (§1.1). Each expectation is a closed-form value.
// Suite names start with "unit" so that `ctest -R unit` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contact/ContactLaw.h"

namespace {

using dembreak::ContactStiffness;
using dembreak::LinearContact;
using dembreak::StiffnessConvention;
using dembreak::Vec3;
using dembreak::WallLength;

// All stiffnesses are a handful of multiplications and one division: a few ulps at most.
constexpr double kRel = 1e-14;

void expect_rel(double actual, double expected, double rel = kRel) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << "actual " << actual << " expected " << expected;
}

LinearContact pfc4(double ec, double kappa) {
  LinearContact law;
  law.convention = StiffnessConvention::pfc4;
  law.modulus = ec;
  law.kn_over_ks = kappa;
  return law;
}

LinearContact pfc5(double estar, double kappa, WallLength wl = WallLength::R) {
  LinearContact law;
  law.convention = StiffnessConvention::pfc5;
  law.modulus = estar;
  law.kn_over_ks = kappa;
  law.wall_length = wl;
  return law;
}

TEST(unitLinearContactStiffness, Pfc4UnequalBallsSeriesSprings) {
  const double ec = 7e9, ra = 0.4e-3, rb = 1.3e-3;
  const ContactStiffness k = pfc4(ec, 5.0).pair(ra, rb, 1.0, 1.0);
  expect_rel(k.kn, 4.0 * ec * ra * rb / (ra + rb));
  expect_rel(k.ks, k.kn / 5.0);
  // Symmetric in A and B.
  const ContactStiffness k2 = pfc4(ec, 5.0).pair(rb, ra, 1.0, 1.0);
  EXPECT_EQ(k.kn, k2.kn);
  EXPECT_EQ(k.ks, k2.ks);
}

TEST(unitLinearContactStiffness, Pfc4EqualBallsIsTwoEcR) {
  const double ec = 7e9, r = 0.4e-3;
  const ContactStiffness k = pfc4(ec, 2.5).pair(r, r, 1.0, 1.0);
  expect_rel(k.kn, 2.0 * ec * r);
  expect_rel(k.ks, 2.0 * ec * r / 2.5);
}

TEST(unitLinearContactStiffness, Pfc4WallMirrorsBallTwoEcR) {
  const double ec = 7e9, r = 0.7e-3;
  const ContactStiffness k = pfc4(ec, 5.0).wall(r, 1.0);
  expect_rel(k.kn, 2.0 * ec * r);
  expect_rel(k.ks, 2.0 * ec * r / 5.0);
}

TEST(unitLinearContactStiffness, Pfc4StiffnessFactorScalesBallSpring) {
  // Ball A's spring scaled by s: series of 4 E s R_A and 4 E R_B.
  const double ec = 7e9, ra = 0.5e-3, rb = 0.9e-3, s = 0.5;
  const ContactStiffness k = pfc4(ec, 5.0).pair(ra, rb, s, 1.0);
  const double ka = 4.0 * ec * ra * s, kb = 4.0 * ec * rb;
  expect_rel(k.kn, ka * kb / (ka + kb));
  expect_rel(pfc4(ec, 5.0).wall(ra, s).kn, 2.0 * ec * ra * s);
  // A fully softened ball (s = 0, drilling) carries nothing.
  EXPECT_EQ(pfc4(ec, 5.0).pair(ra, rb, 0.0, 1.0).kn, 0.0);
}

TEST(unitLinearContactStiffness, Pfc5BallBall) {
  const double e = 7e9, ra = 0.4e-3, rb = 1.3e-3;
  const ContactStiffness k = pfc5(e, 5.0).pair(ra, rb, 1.0, 1.0);
  expect_rel(k.kn, std::numbers::pi * ra * ra * e / (ra + rb));
  expect_rel(k.ks, k.kn / 5.0);
}

TEST(unitLinearContactStiffness, Pfc5OverPfc4Ratio) {
  const double e = 7e9;
  // Equal balls: (B)/(A) = π/4 (docs/model.md §1.2).
  const double r = 0.4e-3;
  expect_rel(pfc5(e, 5.0).pair(r, r, 1.0, 1.0).kn / pfc4(e, 5.0).pair(r, r, 1.0, 1.0).kn,
             std::numbers::pi / 4.0);
  // General radii: (B)/(A) = π r_min / (4 r_max).
  const double ra = 0.4e-3, rb = 1.3e-3;
  expect_rel(pfc5(e, 5.0).pair(ra, rb, 1.0, 1.0).kn / pfc4(e, 5.0).pair(ra, rb, 1.0, 1.0).kn,
             std::numbers::pi * ra / (4.0 * rb));
}

TEST(unitLinearContactStiffness, Pfc5Wall) {
  const double e = 7e9, r = 0.6e-3;
  // L = R: K_n = π R E*, twice the equal-ball contact (docs/model.md §1.2 B).
  const ContactStiffness k = pfc5(e, 5.0).wall(r, 1.0);
  expect_rel(k.kn, std::numbers::pi * r * e);
  expect_rel(k.ks, k.kn / 5.0);
  expect_rel(k.kn / pfc5(e, 5.0).pair(r, r, 1.0, 1.0).kn, 2.0);
  // Option L = 2R.
  expect_rel(pfc5(e, 5.0, WallLength::twoR).wall(r, 1.0).kn, std::numbers::pi * r * e / 2.0);
}

TEST(unitLinearContactStiffness, ConstantConvention) {
  LinearContact law;
  law.convention = StiffnessConvention::constant;
  law.kn = 1.0e6;
  law.ks = 3.0e5;
  const ContactStiffness k = law.pair(0.4e-3, 1.3e-3, 1.0, 1.0);
  EXPECT_EQ(k.kn, 1.0e6);
  EXPECT_EQ(k.ks, 3.0e5);
  const ContactStiffness w = law.wall(0.4e-3, 1.0);
  EXPECT_EQ(w.kn, 1.0e6);
  EXPECT_EQ(w.ks, 3.0e5);
}

TEST(unitLinearContactStiffness, KsIsKnOverKappa) {
  // κ = 0.2 is the literal Table 1 value (docs/model.md §2.6): K_s = 5 K_n.
  for (double kappa : {0.2, 1.0, 2.5, 5.0}) {
    const ContactStiffness k4 = pfc4(7e9, kappa).pair(0.5e-3, 0.8e-3, 1.0, 1.0);
    expect_rel(k4.ks, k4.kn / kappa);
    const ContactStiffness k5 = pfc5(7e9, kappa).pair(0.5e-3, 0.8e-3, 1.0, 1.0);
    expect_rel(k5.ks, k5.kn / kappa);
  }
}

TEST(unitLinearContactStiffness, SeriesFactor) {
  EXPECT_EQ(LinearContact::series_factor(1.0, 1.0), 1.0);
  expect_rel(LinearContact::series_factor(0.5, 0.5), 0.5);
  expect_rel(LinearContact::series_factor(0.5, 1.0), 2.0 * 0.5 / 1.5);
  EXPECT_EQ(LinearContact::series_factor(0.0, 0.0), 0.0);
}

// --- shear update helpers (docs/model.md §1.1) ---

TEST(unitShearUpdate, RotateIntoPlaneKeepsMagnitudeAndIsTangent) {
  const Vec3 fs{0.0, 2.0, 1.0};  // ⊥ n_old = x
  const Vec3 n_old{1.0, 0.0, 0.0};
  const double th = 0.01;
  const Vec3 n_new{std::cos(th), std::sin(th), 0.0};
  const Vec3 out = dembreak::rotate_into_plane(fs, n_old, n_new, Vec3{});
  EXPECT_NEAR(norm(out), norm(fs), 1e-15 * norm(fs));  // magnitude restored: rounding only
  EXPECT_LT(std::abs(dot(out, n_new)), 1e-15 * norm(fs));
}

TEST(unitShearUpdate, ProjectionRotationKeepsMagnitudeAndIsTangent) {
  // The ball–ball form needs no previous normal: F_s ⊥ n_old = x, the normal tilts by θ in x–y.
  const Vec3 fs{0.0, 2.0, 1.0};
  const double th = 0.01;
  const Vec3 n_new{std::cos(th), std::sin(th), 0.0};
  const Vec3 out = dembreak::rotate_shear_into_plane(fs, n_new, 0.0);
  EXPECT_NEAR(norm(out), norm(fs), 1e-15 * norm(fs));  // magnitude restored: rounding only
  EXPECT_LT(std::abs(dot(out, n_new)), 1e-15 * norm(fs));
  // Projection keeps the component along the tilt axis z and shrinks the one along the tilt
  // direction by cos θ before the magnitude is restored: out ∝ (−sinθ cosθ F_y, cos²θ F_y, F_z).
  const double c = std::cos(th), s = std::sin(th);
  const Vec3 dir{-s * c * fs.y, c * c * fs.y, fs.z};
  const Vec3 expected = dir * (norm(fs) / norm(dir));
  EXPECT_LT(norm(out - expected), 1e-15 * norm(fs));
}

TEST(unitShearUpdate, ProjectionRotationSpinTurnsAboutNormal) {
  // Pure spin: F ← F + s n × F, then |F| restored, turns F_s about n by atan(s).
  const Vec3 n{0.0, 0.0, 1.0};
  const Vec3 fs{3.0, 0.0, 0.0};
  const double spin = 1e-3;
  const Vec3 out = dembreak::rotate_shear_into_plane(fs, n, spin);
  const double a = std::atan(spin);
  EXPECT_LT(norm(out - Vec3{3.0 * std::cos(a), 3.0 * std::sin(a), 0.0}), 1e-15 * 3.0);
  // No stored force stays none (no 0/0).
  EXPECT_EQ(norm(dembreak::rotate_shear_into_plane(Vec3{}, n, spin)), 0.0);
}

TEST(unitShearUpdate, CoulombScale) {
  EXPECT_EQ(dembreak::coulomb_scale(0.25, 1.0), 1.0);   // |F_s| = 0.5 < μF_n = 1: sticks
  EXPECT_EQ(dembreak::coulomb_scale(4.0, 1.0), 0.5);    // |F_s| = 2: scaled to 1
  EXPECT_EQ(dembreak::coulomb_scale(4.0, 0.0), 0.0);    // no normal force: no shear force
  EXPECT_EQ(dembreak::coulomb_scale(0.0, 0.0), 1.0);    // nothing to scale
}

TEST(unitShearUpdate, CoulombCap) {
  Vec3 fs{};
  const Vec3 n{0, 0, 1};
  // Elastic increment −K_s ΔU_s, below the cap: stays elastic.
  bool slides = dembreak::update_shear_force(fs, n, n, false, Vec3{}, Vec3{1e-6, 0, 0}, 1e5, 1.0);
  EXPECT_FALSE(slides);
  EXPECT_DOUBLE_EQ(fs.x, -0.1);
  // Above the cap: scaled to μ F_n, direction kept.
  slides = dembreak::update_shear_force(fs, n, n, true, Vec3{}, Vec3{0, 2e-5, 0}, 1e5, 1.0);
  EXPECT_TRUE(slides);
  EXPECT_NEAR(norm(fs), 1.0, 1e-15);
  EXPECT_NEAR(fs.y / fs.x, 20.0, 1e-12);
  // A contact that was not touching starts from zero shear force.
  fs = Vec3{5, 0, 0};
  dembreak::update_shear_force(fs, n, n, false, Vec3{}, Vec3{}, 1e5, 1.0);
  EXPECT_EQ(norm(fs), 0.0);
}

}  // namespace
