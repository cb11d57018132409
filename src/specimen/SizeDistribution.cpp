#include "specimen/SizeDistribution.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/Error.h"
#include "specimen/CsvLine.h"

namespace dembreak {

namespace {

/// ∫_a^b R^s dR.
double power_integral(double a, double b, double s) {
  if (s == -1.0) return std::log(b / a);
  return (std::pow(b, s + 1.0) - std::pow(a, s + 1.0)) / (s + 1.0);
}

}  // namespace

std::optional<SizeDistribution::TableFault> SizeDistribution::check_table(const std::vector<double>& size,
                                                                          const std::vector<double>& passing) {
  if (size.size() != passing.size())
    return TableFault{"passing", fmt::format("has {} values but there are {} sizes; give one fraction per size",
                                             passing.size(), size.size())};
  if (size.size() < 2)
    return TableFault{"diameters", fmt::format("has {} value(s); a table needs at least two rows", size.size())};
  for (std::size_t k = 0; k < size.size(); ++k) {
    if (!(size[k] > 0.0) || !std::isfinite(size[k]))
      return TableFault{"diameters", fmt::format("element {} = {:.9g} m is not a positive size", k, size[k])};
    if (k > 0 && !(size[k] > size[k - 1]))
      return TableFault{"diameters", fmt::format("element {} = {:.9g} m does not exceed element {} = {:.9g} m; sizes must "
                                                 "increase strictly",
                                                 k, size[k], k - 1, size[k - 1])};
    if (!std::isfinite(passing[k]))
      return TableFault{"passing", fmt::format("element {} = {:.9g} is not a finite fraction", k, passing[k])};
    if (k > 0 && passing[k] < passing[k - 1])
      return TableFault{"passing", fmt::format("element {} = {:.9g} is below element {} = {:.9g}; a cumulative fraction "
                                               "passing must not decrease",
                                               k, passing[k], k - 1, passing[k - 1])};
  }
  if (std::abs(passing.front()) > 1e-9)
    return TableFault{"passing", fmt::format("element 0 = {:.9g} must be 0: the curve starts at the smallest size",
                                             passing.front())};
  if (std::abs(passing.back() - 1.0) > 1e-9)
    return TableFault{"passing", fmt::format("element {} = {:.9g} must be 1 (fractions, not percent): the curve ends at "
                                             "the largest size",
                                             passing.size() - 1, passing.back())};
  return std::nullopt;
}

SizeDistribution SizeDistribution::uniform(double r_min, double r_max) {
  SizeDistribution d;
  d.radius_ = {r_min, r_max};
  d.passing_ = {0.0, 1.0};
  d.number_cdf_ = {0.0, 1.0};
  d.mass_cdf_ = {0.0, 1.0};
  d.mean_cube_ = r_max > r_min ? power_integral(r_min, r_max, 3.0) / (r_max - r_min) : r_min * r_min * r_min;
  return d;
}

double SizeDistribution::beta() const {
  if (uniform_) return 0.0;
  if (interpolation_ == Interpolation::linear) return basis_ == Basis::number ? 0.0 : -3.0;
  return basis_ == Basis::number ? -1.0 : -4.0;
}

SizeDistribution SizeDistribution::table(std::vector<double> radius, std::vector<double> passing, Basis basis,
                                         Interpolation interpolation) {
  if (const auto fault = check_table(radius, passing))
    throw InputError(fmt::format("size distribution table: {}: {}", fault->key == "diameters" ? "radii" : fault->key,
                                 fault->message));
  SizeDistribution d;
  d.uniform_ = false;
  d.basis_ = basis;
  d.interpolation_ = interpolation;
  d.radius_ = std::move(radius);
  d.passing_ = std::move(passing);
  // Bin k holds the given fraction w_k; its number density c_k R^β integrates to w_k by number
  // (∫R^β) or by mass (∫R^(β+3), mass ∝ R³ at one grain density), which fixes c_k; its number and
  // mass follow as c_k ∫R^β and c_k ∫R^(β+3).
  const double b = d.beta();
  double number = 0.0, mass = 0.0;
  d.number_cdf_ = {0.0};
  d.mass_cdf_ = {0.0};
  for (std::size_t k = 1; k < d.radius_.size(); ++k) {
    const double lo = d.radius_[k - 1], hi = d.radius_[k], w = d.passing_[k] - d.passing_[k - 1];
    const double j_number = power_integral(lo, hi, b), j_mass = power_integral(lo, hi, b + 3.0);
    const double c = w / (basis == Basis::number ? j_number : j_mass);
    number += c * j_number;
    mass += c * j_mass;
    d.number_cdf_.push_back(number);
    d.mass_cdf_.push_back(mass);
  }
  for (double& v : d.number_cdf_) v /= number;
  for (double& v : d.mass_cdf_) v /= mass;
  d.number_cdf_.back() = 1.0;
  d.mass_cdf_.back() = 1.0;
  d.mean_cube_ = mass / number;
  return d;
}

double SizeDistribution::passing_by_number(double r) const {
  if (r <= radius_.front()) return 0.0;
  if (r >= radius_.back()) return 1.0;
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(radius_.begin(), radius_.end(), r) - radius_.begin());
  const double lo = radius_[k - 1], hi = radius_[k], b = beta();
  return number_cdf_[k - 1] + (number_cdf_[k] - number_cdf_[k - 1]) * power_integral(lo, r, b) /
                                  power_integral(lo, hi, b);
}

double SizeDistribution::passing_by_mass(double r) const {
  if (r <= radius_.front()) return 0.0;
  if (r >= radius_.back()) return 1.0;
  const std::size_t k =
      static_cast<std::size_t>(std::upper_bound(radius_.begin(), radius_.end(), r) - radius_.begin());
  const double lo = radius_[k - 1], hi = radius_[k], b = beta() + 3.0;
  return mass_cdf_[k - 1] + (mass_cdf_[k] - mass_cdf_[k - 1]) * power_integral(lo, r, b) /
                                power_integral(lo, hi, b);
}

double SizeDistribution::mean_volume() const { return (4.0 / 3.0) * std::numbers::pi * mean_cube_; }

SizeDistribution SizeDistribution::from_csv(const std::filesystem::path& file, Basis basis,
                                            Interpolation interpolation) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("size distribution file '{}': cannot open it", file.string()));
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  std::string size_col, pass_col;
  std::getline(header, size_col, ',');
  std::getline(header, pass_col, ',');
  size_col = trim_blanks(size_col);
  pass_col = trim_blanks(pass_col);
  const double size_scale = size_col == "radius_m"      ? 1.0
                            : size_col == "radius_mm"   ? 1e-3
                            : size_col == "diameter_m"  ? 0.5
                            : size_col == "diameter_mm" ? 0.5e-3
                                                        : 0.0;
  const double pass_scale = pass_col == "passing" ? 1.0 : pass_col == "passing_percent" ? 0.01 : 0.0;
  if (size_scale == 0.0 || pass_scale == 0.0)
    throw InputError(fmt::format("size distribution file '{}': header '{}' must name the columns radius_m, "
                                 "radius_mm, diameter_m or diameter_mm, then passing or passing_percent",
                                 file.string(), quoted_line(line)));
  std::vector<double> radius, passing;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim_blanks(line).empty()) continue;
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
                                   line_no, quoted_line(line)));
    }
  }
  try {
    return table(std::move(radius), std::move(passing), basis, interpolation);
  } catch (const InputError& e) {
    throw InputError(fmt::format("'{}': {}", file.string(), e.what()));
  }
}

double SizeDistribution::draw(Random& rng) const {
  if (uniform_) return rng.uniform(radius_.front(), radius_.back());
  const double u = rng.uniform();
  // Bin by number, then the inverse of the bin's R^β number density.
  const std::size_t k = static_cast<std::size_t>(
      std::upper_bound(number_cdf_.begin() + 1, number_cdf_.end(), u) - number_cdf_.begin());
  const std::size_t bin = std::min(k, number_cdf_.size() - 1) - 1;
  const double a = radius_[bin], b = radius_[bin + 1], v = rng.uniform();
  const double s = beta() + 1.0;
  if (s == 1.0) return a + (b - a) * v;
  if (s == 0.0) return a * std::exp(v * std::log(b / a));
  // R = (a^s − v (a^s − b^s))^(1/s); s = −2 (mass, linear) and −3 (mass, log) in closed form.
  if (s == -2.0) {
    const double ia = 1.0 / (a * a), ib = 1.0 / (b * b);
    return 1.0 / std::sqrt(ia - v * (ia - ib));
  }
  if (s == -3.0) {
    const double ia = 1.0 / (a * a * a), ib = 1.0 / (b * b * b);
    return 1.0 / std::cbrt(ia - v * (ia - ib));
  }
  return std::pow(std::pow(a, s) - v * (std::pow(a, s) - std::pow(b, s)), 1.0 / s);
}

}  // namespace dembreak
