// Mohr–Coulomb fit and E50/ν extraction on synthetic triaxial results with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/ParticleStore.h"
#include "triaxial/TriaxialAnalysis.h"
#include "triaxial/TriaxialTest.h"

using namespace dembreak;

TEST(unitMohrCoulombFit, RecoversCohesionAndFrictionAngleExactly) {
  // The study's c = 4.3 MPa, φ = 46.5°: N = (1 + sin φ)/(1 − sin φ), C0 = 2 c √N.
  const double phi = 46.5 * std::numbers::pi / 180.0, c = 4.3e6;
  const double N = (1 + std::sin(phi)) / (1 - std::sin(phi)), C0 = 2 * c * std::sqrt(N);
  const std::vector<double> s3{0.0, 5e6, 10e6, 20e6};
  std::vector<double> s1;
  for (const double v : s3) s1.push_back(C0 + N * v);
  const MohrCoulombFit f = fit_mohr_coulomb(s3, s1);
  EXPECT_NEAR(f.cohesion, c, 1e-6 * c);
  EXPECT_NEAR(f.friction_angle_deg, 46.5, 1e-9);
  EXPECT_NEAR(f.uniaxial_strength, C0, 1e-6 * C0);
  EXPECT_NEAR(f.rms_residual, 0.0, 1e-3);
  ASSERT_EQ(f.residuals.size(), 4u);
}

TEST(unitMohrCoulombFit, LeastSquaresResidualsOfScatteredPeaks) {
  // Peaks off a line by ±1 MPa alternately: the fit is the least-squares line, residuals sum to 0.
  const std::vector<double> s3{0.0, 5e6, 10e6, 20e6};
  const std::vector<double> s1{20e6 + 1e6, 50e6 - 1e6, 80e6 + 1e6, 140e6 - 1e6};
  const MohrCoulombFit f = fit_mohr_coulomb(s3, s1);
  double sum = 0.0;
  for (const double r : f.residuals) sum += r;
  EXPECT_NEAR(sum, 0.0, 1e-3);
  EXPECT_GT(f.rms_residual, 0.5e6);
  EXPECT_NEAR(f.flow_factor, 6.0, 0.1);
}

TEST(unitMohrCoulombFit, RefusesDegeneratePeaks) {
  EXPECT_THROW(fit_mohr_coulomb({5e6}, {40e6}), std::invalid_argument);
  EXPECT_THROW(fit_mohr_coulomb({5e6, 5e6}, {40e6, 41e6}), std::invalid_argument);
  EXPECT_THROW(fit_mohr_coulomb({0.0, 10e6}, {20e6, 25e6}), std::invalid_argument);  // N = 0.5
}

TEST(unitElasticFromCurve, LinearElasticCurveGivesItsModulusAndPoissonRatio) {
  // q = E ε_a, ε_lat = −ν ε_a up to the peak, then softening.
  const double E = 12e9, nu = 0.2;
  std::vector<TriaxialPoint> curve;
  for (int k = 0; k <= 100; ++k) {
    const double ea = 1e-4 * k;
    curve.push_back({ea, -nu * ea, E * ea});
  }
  for (int k = 1; k <= 20; ++k) curve.push_back({1e-2 + 1e-4 * k, -nu * 1e-2, E * 1e-2 * (1.0 - 0.02 * k)});
  const ElasticFromCurve e = elastic_from_curve(curve);
  EXPECT_NEAR(e.young_modulus_50, E, 1e-6 * E);
  EXPECT_NEAR(e.poisson_ratio, nu, 1e-9);
  EXPECT_NEAR(e.peak_deviatoric_stress, E * 1e-2, 1.0);
  EXPECT_NEAR(e.axial_strain_at_peak, 1e-2, 1e-12);
}

TEST(unitElasticFromCurve, SecantModulusOfAHardeningCurveIsTakenAtHalfPeak) {
  // q = A ε_a^0.5: the secant through the origin and q_max/2 is not the initial tangent.
  std::vector<TriaxialPoint> curve;
  const double A = 1e9;
  for (int k = 0; k <= 1000; ++k) {
    const double ea = 1e-5 * k;
    curve.push_back({ea, 0.0, A * std::sqrt(ea)});
  }
  const ElasticFromCurve e = elastic_from_curve(curve);
  const double qmax = A * std::sqrt(1e-2), ea_half = (0.5 * qmax / A) * (0.5 * qmax / A);
  EXPECT_NEAR(e.young_modulus_50, 0.5 * qmax / ea_half, 0.01 * 0.5 * qmax / ea_half);
}

TEST(unitElasticFromCurve, SecantPoissonRatioAtAFractionOfThePeak) {
  // q = E ε_a up to ε_a = 1 %, ε_lat = −(0.2 + 10 ε_a) ε_a: the secant ν = 0.2 + 10 ε_a grows
  // with the load, 0.21 at q = 10 % of the peak (ε_a = 0.1 %) and 0.25 at half of it.
  const double E = 3e9;
  std::vector<TriaxialPoint> curve;
  for (int k = 0; k <= 1000; ++k) {
    const double ea = 1e-5 * k;
    curve.push_back({ea, -(0.2 + 10.0 * ea) * ea, E * ea});
  }
  const SecantProperties small = secant_at(curve, 0.1), half = secant_at(curve, 0.5);
  EXPECT_NEAR(small.poisson_ratio, 0.21, 1e-9);
  EXPECT_NEAR(half.poisson_ratio, 0.25, 1e-9);
  EXPECT_NEAR(small.modulus, E, 1e-6 * E);
  EXPECT_EQ(half.poisson_ratio, elastic_from_curve(curve).poisson_ratio);
  EXPECT_THROW(secant_at(curve, 0.0), std::invalid_argument);
  EXPECT_THROW(secant_at(curve, 1.5), std::invalid_argument);
}

TEST(unitElasticFromCurve, RefusesCurvesWithoutARise) {
  EXPECT_THROW(elastic_from_curve({{0.0, 0.0, 1e6}}), std::invalid_argument);
  EXPECT_THROW(elastic_from_curve({{0.0, 0.0, 1e6}, {1e-3, 0.0, 1e6}}), std::invalid_argument);
}

TEST(unitBulkStrainGauge, RecoversAUniformStrainOfScatteredBallsAfterReordering) {
  // Balls at scattered points; each moves by u = −ε x (compression positive) plus a rigid
  // translation; the slots are then reversed, as a Morton re-sort would reorder them.
  ParticleStore p;
  for (int k = 0; k < 50; ++k) {
    ParticleInit b;
    b.position = Vec3{std::fmod(0.37 * k, 1.0), std::fmod(0.61 * k, 1.3), std::fmod(0.83 * k, 0.7)};
    b.radius = 0.01;
    b.density = 2650.0;
    p.add(b);
  }
  const BulkStrainGauge gauge(p);
  const Vec3 strain{2e-3, -5e-4, 1e-3};
  ParticleStore q;
  for (std::size_t i = p.size(); i-- > 0;) {
    ParticleInit b;
    const Vec3 x = p.position[i];
    b.position = Vec3{x.x * (1 - strain.x), x.y * (1 - strain.y), x.z * (1 - strain.z)} + Vec3{1e-3, 2e-3, -1e-3};
    b.radius = 0.01;
    b.density = 2650.0;
    q.add(b);
  }
  // q's ids count up in reversed order: re-label them with the original ids.
  for (std::size_t i = 0; i < q.size(); ++i) q.id[i] = p.id[p.size() - 1 - i];
  const Vec3 e = gauge.normal_strain(q);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(e[k], strain[k], 1e-12) << "axis " << k;
}
