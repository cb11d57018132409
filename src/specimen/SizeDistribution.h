#pragma once
// Grain-size distributions for specimen generation (physics.md §5.1 step 2): uniform in radius,
// or a tabulated cumulative curve (the study's Fig. 2 kind: percent passing against size).
#include <filesystem>
#include <string>
#include <vector>

#include "core/Random.h"

namespace dembreak {

class SizeDistribution {
 public:
  enum class Basis { mass, number };

  /// Uniform on [r_min, r_max).
  static SizeDistribution uniform(double r_min, double r_max);
  /// A cumulative table: radii ascending, fraction passing ascending from 0 to 1. With the mass
  /// basis the fraction is by mass (sieve curves), with the number basis by count. Between
  /// points the curve is linear in R.
  static SizeDistribution table(std::vector<double> radius, std::vector<double> passing, Basis basis);
  /// Reads a CSV with a header: the first column `radius_m`, `radius_mm`, `diameter_m` or
  /// `diameter_mm`, the second `passing` (fraction) or `passing_percent`. Throws InputError
  /// naming the file, line and fault.
  static SizeDistribution from_csv(const std::filesystem::path& file, Basis basis);

  double draw(Random& rng) const;
  double min_radius() const { return radius_.front(); }
  double max_radius() const { return radius_.back(); }
  bool is_uniform() const { return uniform_; }

 private:
  bool uniform_ = true;
  std::vector<double> radius_;       ///< bin edges
  std::vector<double> bin_weight_;   ///< cumulative probability by number of each bin's end
  Basis basis_ = Basis::number;
};

}  // namespace dembreak
