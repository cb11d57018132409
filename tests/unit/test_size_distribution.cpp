// Tabulated grain-size distributions: samples reproduce the curve by mass or by number.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/Error.h"
#include "core/Random.h"
#include "specimen/SizeDistribution.h"

namespace dembreak {
namespace {

/// Fraction (by mass or by count) of n samples with R below r.
double fraction_below(const SizeDistribution& d, double r, bool by_mass, int n = 200000) {
  Random rng(11);
  double below = 0.0, total = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = d.draw(rng);
    const double w = by_mass ? x * x * x : 1.0;
    total += w;
    if (x < r) below += w;
  }
  return below / total;
}

TEST(unitSizeDistribution, MassBasisSamplesFollowTheSieveCurve) {
  const auto d = SizeDistribution::table({0.4e-3, 0.8e-3, 1.3e-3}, {0.0, 0.3, 1.0}, SizeDistribution::Basis::mass);
  EXPECT_NEAR(fraction_below(d, 0.8e-3, true), 0.30, 0.005);
  // Linear in R between table points: half of the first bin holds half of its mass.
  EXPECT_NEAR(fraction_below(d, 0.6e-3, true), 0.15, 0.005);
  EXPECT_NEAR(fraction_below(d, 1.05e-3, true), 0.65, 0.005);
}

TEST(unitSizeDistribution, NumberBasisSamplesFollowTheCountCurve) {
  const auto d = SizeDistribution::table({0.4e-3, 0.8e-3, 1.3e-3}, {0.0, 0.3, 1.0}, SizeDistribution::Basis::number);
  EXPECT_NEAR(fraction_below(d, 0.8e-3, false), 0.30, 0.005);
  EXPECT_NEAR(fraction_below(d, 0.6e-3, false), 0.15, 0.005);
}

TEST(unitSizeDistribution, ReadsDiameterAndPercentColumns) {
  const auto file = std::filesystem::temp_directory_path() / "dembreak_psd_test.csv";
  std::ofstream(file) << "diameter_mm,passing_percent\n0.8,0\n1.6,30\n2.6,100\n";
  const auto d = SizeDistribution::from_csv(file, SizeDistribution::Basis::mass);
  EXPECT_DOUBLE_EQ(d.min_radius(), 0.4e-3);
  EXPECT_DOUBLE_EQ(d.max_radius(), 1.3e-3);
  EXPECT_NEAR(fraction_below(d, 0.8e-3, true, 50000), 0.30, 0.01);
  std::ofstream(file) << "size,passing\n1,0\n2,1\n";
  EXPECT_THROW(SizeDistribution::from_csv(file, SizeDistribution::Basis::mass), InputError);
  std::ofstream(file) << "radius_mm,passing\n1,0\n0.5,1\n";
  EXPECT_THROW(SizeDistribution::from_csv(file, SizeDistribution::Basis::mass), InputError);
  std::ofstream(file) << "radius_mm,passing\n1,0\n2,0.9\n";
  EXPECT_THROW(SizeDistribution::from_csv(file, SizeDistribution::Basis::mass), InputError);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace dembreak
