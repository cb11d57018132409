// The contact-law evaluator (contact/ContactLaw.h): the Hertz–Mindlin response against Hertz's and
// Mindlin's closed forms, its tangent stiffness against a finite difference, its energy against
// the work integral, the stiffness factor of crushing, and the dispatch of visit_law.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "contact/ContactLaw.h"

namespace {

using namespace dembreak;

HertzMindlinLaw law(double g, double nu) {
  HertzMindlinLaw l;
  l.p.shear_modulus = g;
  l.p.poisson_ratio = nu;
  return l;
}

TEST(unitContactLaw, HertzNormalForceAndStiffness) {
  const double g = 4e9, nu = 0.27, ra = 1.1e-3, rb = 0.7e-3, u = 3e-6;
  const NormalResponse nr = law(g, nu).pair(ra, rb, 1.0, 1.0, u);
  // Hertz (Johnson §4.2): F = (4/3) E* √R* U^{3/2}, E* = G/(1 − ν) for one material, R* = R_A R_B/(R_A + R_B).
  const double estar = g / (1.0 - nu), rstar = ra * rb / (ra + rb);
  EXPECT_NEAR(nr.fn / ((4.0 / 3.0) * estar * std::sqrt(rstar) * std::pow(u, 1.5)), 1.0, 1e-14);
  // K_n = dF/dU: central difference, error O(h²) ~ 1e-10.
  const double h = 1e-4 * u;
  const double dfdu =
      (law(g, nu).pair(ra, rb, 1.0, 1.0, u + h).fn - law(g, nu).pair(ra, rb, 1.0, 1.0, u - h).fn) / (2 * h);
  EXPECT_NEAR(nr.kn / dfdu, 1.0, 1e-8);
  // Mindlin: K_s = 8 G* √(R* U), G* = G/(2(2 − ν)); PFC's form 2 (3 G² (1 − ν) R̄ F_n)^{1/3} / (2 − ν).
  EXPECT_NEAR(nr.ks / (8.0 * g / (2.0 * (2.0 - nu)) * std::sqrt(rstar * u)), 1.0, 1e-14);
  const double rbar = 2.0 * rstar;
  EXPECT_NEAR(nr.ks / (2.0 * std::cbrt(3.0 * g * g * (1.0 - nu) * rbar * nr.fn) / (2.0 - nu)), 1.0, 1e-14);
}

TEST(unitContactLaw, HertzOpenContactExertsNothing) {
  for (const double u : {0.0, -1e-6}) {
    const NormalResponse nr = law(4e9, 0.2).pair(1e-3, 1e-3, 1.0, 1.0, u);
    EXPECT_EQ(nr.fn, 0.0);
    EXPECT_EQ(nr.kn, 0.0);
    EXPECT_EQ(nr.ks, 0.0);
    EXPECT_EQ(HertzMindlinLaw::normal_energy(nr, u), 0.0);
  }
}

TEST(unitContactLaw, HertzEnergyIsTheWorkOfTheNormalForce) {
  const auto l = law(2e9, 0.3);
  const double u = 5e-6;
  // ∫₀^U F dU by the midpoint rule (error ~ 1e-9 relative with 20,000 intervals of a U^{3/2} law).
  const int n = 20000;
  double work = 0.0;
  for (int k = 0; k < n; ++k) work += l.pair(1e-3, 2e-3, 1.0, 1.0, (k + 0.5) * u / n).fn * (u / n);
  EXPECT_NEAR(HertzMindlinLaw::normal_energy(l.pair(1e-3, 2e-3, 1.0, 1.0, u), u) / work, 1.0, 1e-7);
}

TEST(unitContactLaw, HertzWallIsTheMirrorBall) {
  const auto l = law(3e9, 0.25);
  const NormalResponse w = l.wall(0.9e-3, 1.0, 2e-6), b = l.pair(0.9e-3, 0.9e-3, 1.0, 1.0, 2e-6);
  EXPECT_DOUBLE_EQ(w.fn, b.fn);
  EXPECT_DOUBLE_EQ(w.kn, b.kn);
  EXPECT_DOUBLE_EQ(w.ks, b.ks);
}

TEST(unitContactLaw, StiffnessFactorScalesTheHertzSprings) {
  // Crushing (docs/model.md §6.3) scales the springs as for the linear law: the series factor
  // 2 s_A s_B / (s_A + s_B), so one halved grain gives 2/3.
  const auto l = law(3e9, 0.25);
  const NormalResponse full = l.pair(1e-3, 1e-3, 1.0, 1.0, 2e-6), soft = l.pair(1e-3, 1e-3, 0.5, 1.0, 2e-6);
  EXPECT_NEAR(soft.fn / full.fn, 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(soft.kn / full.kn, 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(soft.ks / full.ks, 2.0 / 3.0, 1e-14);
  EXPECT_NEAR(l.wall(1e-3, 0.5, 2e-6).fn / l.wall(1e-3, 1.0, 2e-6).fn, 0.5, 1e-14);
}

TEST(unitContactLaw, LinearLawMatchesItsStiffness) {
  LinearContact p;
  p.convention = StiffnessConvention::pfc4;
  p.modulus = 7e9;
  const LinearLaw<StiffnessConvention::pfc4> l{p};
  const NormalResponse nr = l.pair(1e-3, 0.5e-3, 1.0, 1.0, 2e-6);
  const ContactStiffness k = p.pair(1e-3, 0.5e-3, 1.0, 1.0);
  EXPECT_EQ(nr.kn, k.kn);
  EXPECT_EQ(nr.ks, k.ks);
  EXPECT_EQ(nr.fn, k.kn * 2e-6);
  EXPECT_EQ(LinearLaw<StiffnessConvention::pfc4>::normal_energy(nr, 2e-6), 0.5 * k.kn * 2e-6 * 2e-6);
}

TEST(unitContactLaw, VisitLawPicksTheScenarioLaw) {
  ContactLaw c;
  c.linear.convention = StiffnessConvention::pfc5;
  EXPECT_TRUE(visit_law(c, [](const auto& l) {
    return std::is_same_v<std::decay_t<decltype(l)>, LinearLaw<StiffnessConvention::pfc5>>;
  }));
  c.model = ContactModel::hertz_mindlin;
  EXPECT_TRUE(visit_law(c, [](const auto& l) { return std::is_same_v<std::decay_t<decltype(l)>, HertzMindlinLaw>; }));
}

}  // namespace
