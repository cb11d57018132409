#include "specimen/SizeDistribution.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/Error.h"

namespace dembreak {

SizeDistribution SizeDistribution::uniform(double r_min, double r_max) {
  SizeDistribution d;
  d.radius_ = {r_min, r_max};
  return d;
}

SizeDistribution SizeDistribution::table(std::vector<double> radius, std::vector<double> passing, Basis basis) {
  if (radius.size() < 2 || radius.size() != passing.size())
    throw InputError("size distribution table: needs at least two rows of radius and passing fraction");
  for (std::size_t k = 1; k < radius.size(); ++k) {
    if (!(radius[k] > radius[k - 1])) throw InputError("size distribution table: sizes must increase");
    if (passing[k] < passing[k - 1]) throw InputError("size distribution table: passing must not decrease");
  }
  if (!(radius.front() > 0.0)) throw InputError("size distribution table: sizes must be positive");
  if (std::abs(passing.front()) > 1e-9 || std::abs(passing.back() - 1.0) > 1e-9)
    throw InputError(fmt::format("size distribution table: passing must run from 0 to 1 (100 %), got {} to {}",
                                 passing.front(), passing.back()));
  SizeDistribution d;
  d.uniform_ = false;
  d.basis_ = basis;
  d.radius_ = std::move(radius);
  // Number weight of bin [a, b] holding fraction w: by number, w; by mass, with mass spread
  // uniformly in R the number density is ∝ R⁻³, so n ∝ w/(b − a) ∫ R⁻³ dR = w (a⁻² − b⁻²)/(2(b − a)).
  double total = 0.0;
  for (std::size_t k = 1; k < d.radius_.size(); ++k) {
    const double a = d.radius_[k - 1], b = d.radius_[k], w = passing[k] - passing[k - 1];
    total += basis == Basis::number ? w : w * (1.0 / (a * a) - 1.0 / (b * b)) / (2.0 * (b - a));
    d.bin_weight_.push_back(total);
  }
  for (double& c : d.bin_weight_) c /= total;
  return d;
}

SizeDistribution SizeDistribution::from_csv(const std::filesystem::path& file, Basis basis) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("size distribution file '{}': cannot open it", file.string()));
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  std::string size_col, pass_col;
  std::getline(header, size_col, ',');
  std::getline(header, pass_col, ',');
  auto trim = [](std::string s) {
    s.erase(0, s.find_first_not_of(" \t\r"));
    s.erase(s.find_last_not_of(" \t\r") + 1);
    return s;
  };
  size_col = trim(size_col);
  pass_col = trim(pass_col);
  const double size_scale = size_col == "radius_m"      ? 1.0
                            : size_col == "radius_mm"   ? 1e-3
                            : size_col == "diameter_m"  ? 0.5
                            : size_col == "diameter_mm" ? 0.5e-3
                                                        : 0.0;
  const double pass_scale = pass_col == "passing" ? 1.0 : pass_col == "passing_percent" ? 0.01 : 0.0;
  if (size_scale == 0.0 || pass_scale == 0.0)
    throw InputError(fmt::format("size distribution file '{}': header '{}' must name the columns radius_m, "
                                 "radius_mm, diameter_m or diameter_mm, then passing or passing_percent",
                                 file.string(), trim(line)));
  std::vector<double> radius, passing;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    std::stringstream row(line);
    std::string a, b;
    std::getline(row, a, ',');
    std::getline(row, b, ',');
    try {
      std::size_t ea = 0, eb = 0;
      const double size = std::stod(a, &ea), pass = std::stod(b, &eb);
      radius.push_back(size * size_scale);
      passing.push_back(pass * pass_scale);
    } catch (const std::exception&) {
      throw InputError(fmt::format("size distribution file '{}':{}: expected two numbers, got '{}'", file.string(),
                                   line_no, trim(line)));
    }
  }
  try {
    return table(std::move(radius), std::move(passing), basis);
  } catch (const InputError& e) {
    throw InputError(fmt::format("'{}': {}", file.string(), e.what()));
  }
}

double SizeDistribution::draw(Random& rng) const {
  if (uniform_) return rng.uniform(radius_.front(), radius_.back());
  const double u = rng.uniform();
  const std::size_t k = static_cast<std::size_t>(
      std::upper_bound(bin_weight_.begin(), bin_weight_.end(), u) - bin_weight_.begin());
  const std::size_t bin = std::min(k, bin_weight_.size() - 1);
  const double a = radius_[bin], b = radius_[bin + 1], v = rng.uniform();
  if (basis_ == Basis::number) return a + (b - a) * v;
  // Inverse of the R⁻³ density on [a, b]: R = (a⁻² − v (a⁻² − b⁻²))^(−1/2).
  const double ia = 1.0 / (a * a), ib = 1.0 / (b * b);
  return 1.0 / std::sqrt(ia - v * (ia - ib));
}

}  // namespace dembreak
