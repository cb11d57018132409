#include "triaxial/TriaxialAnalysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dembreak {

MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& sigma3, const std::vector<double>& sigma1) {
  if (sigma3.size() != sigma1.size()) throw std::invalid_argument("Mohr-Coulomb fit: σ3 and σ1 differ in length");
  const auto n = static_cast<double>(sigma3.size());
  double m3 = 0.0, m1 = 0.0;
  for (std::size_t k = 0; k < sigma3.size(); ++k) m3 += sigma3[k] / n, m1 += sigma1[k] / n;
  double s33 = 0.0, s31 = 0.0;
  for (std::size_t k = 0; k < sigma3.size(); ++k) {
    s33 += (sigma3[k] - m3) * (sigma3[k] - m3);
    s31 += (sigma3[k] - m3) * (sigma1[k] - m1);
  }
  if (sigma3.size() < 2 || !(s33 > 0.0))
    throw std::invalid_argument("Mohr-Coulomb fit: needs peaks at two or more different confining stresses");
  MohrCoulombFit f;
  f.flow_factor = s31 / s33;
  f.uniaxial_strength = m1 - f.flow_factor * m3;
  if (!(f.flow_factor > 1.0))
    throw std::invalid_argument("Mohr-Coulomb fit: N = dσ1/dσ3 <= 1, no positive friction angle");
  if (f.uniaxial_strength < 0.0) throw std::invalid_argument("Mohr-Coulomb fit: C0 < 0, no cohesion");
  f.friction_angle_deg = std::asin((f.flow_factor - 1.0) / (f.flow_factor + 1.0)) * 180.0 / std::numbers::pi;
  f.cohesion = f.uniaxial_strength / (2.0 * std::sqrt(f.flow_factor));
  double ss = 0.0;
  for (std::size_t k = 0; k < sigma3.size(); ++k) {
    const double r = sigma1[k] - (f.uniaxial_strength + f.flow_factor * sigma3[k]);
    f.residuals.push_back(r);
    ss += r * r;
  }
  f.rms_residual = std::sqrt(ss / n);
  return f;
}

namespace {
/// The first sample of largest q.
std::size_t peak_index(const std::vector<TriaxialPoint>& curve) {
  std::size_t peak = 0;
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (curve[k].deviatoric_stress > curve[peak].deviatoric_stress) peak = k;
  return peak;
}
}  // namespace

SecantProperties secant_at(const std::vector<TriaxialPoint>& curve, double fraction) {
  if (curve.size() < 2) throw std::invalid_argument("triaxial curve: needs at least two points");
  if (!(fraction > 0.0 && fraction <= 1.0)) throw std::invalid_argument("triaxial curve: fraction must be in (0, 1]");
  const std::size_t peak = peak_index(curve);
  const TriaxialPoint& start = curve.front();
  if (!(curve[peak].deviatoric_stress > start.deviatoric_stress))
    throw std::invalid_argument("triaxial curve: the deviatoric stress never rises above its start");
  const double level = fraction * curve[peak].deviatoric_stress;
  // The first crossing of the level on the way up, interpolated between the points around it.
  std::size_t k = 1;
  while (k < peak && curve[k].deviatoric_stress < level) ++k;
  const TriaxialPoint& a = curve[k - 1];
  const TriaxialPoint& b = curve[k];
  const double t = b.deviatoric_stress > a.deviatoric_stress
                       ? std::clamp((level - a.deviatoric_stress) / (b.deviatoric_stress - a.deviatoric_stress), 0.0, 1.0)
                       : 1.0;
  const double ea = a.axial_strain + t * (b.axial_strain - a.axial_strain);
  const double el = a.lateral_strain + t * (b.lateral_strain - a.lateral_strain);
  if (!(ea > start.axial_strain))
    throw std::invalid_argument(fmt::format("triaxial curve: no axial strain before {:g} of the peak", fraction));
  return {(level - start.deviatoric_stress) / (ea - start.axial_strain),
          -(el - start.lateral_strain) / (ea - start.axial_strain)};
}

ElasticFromCurve elastic_from_curve(const std::vector<TriaxialPoint>& curve) {
  const SecantProperties half = secant_at(curve, 0.5);
  const std::size_t peak = peak_index(curve);
  ElasticFromCurve e;
  e.peak_deviatoric_stress = curve[peak].deviatoric_stress;
  e.axial_strain_at_peak = curve[peak].axial_strain;
  e.young_modulus_50 = half.modulus;
  e.poisson_ratio = half.poisson_ratio;
  return e;
}

}  // namespace dembreak
