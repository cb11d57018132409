#include "app/Analytic.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "analytic/Kirsch.h"
#include "analytic/Risnes.h"
#include "core/Error.h"
#include "io/ParameterReader.h"
#include "io/Units.h"

namespace dembreak {

namespace {

struct KirschOptions {
  std::string sigma_H, sigma_h, sigma_v, nu;
  std::vector<std::string> r_over_a;
  std::string theta_step = "5";
};

struct RisnesOptions {
  std::string inner_radius, outer_radius, cohesion, friction_angle, nu, outer_stress;
  int points = 100;
  bool plastic_radius_only = false;
};

/// Scenario rule for option values: plain numbers are SI (angles: degrees), strings may carry units.
double quantity(const std::string& option, const std::string& text, Dimension dim, bool* bare_number = nullptr) {
  std::string error;
  const auto value = parse_quantity(text, dim, error, bare_number);
  if (!value) throw InputError(fmt::format("{} '{}': {}", option, text, error));
  return *value;
}

/// The plausible ranges of the scenario keys that hold the same quantities (io/ParameterTable.h):
/// a stress of the servo targets' range, a radius of the drill's. Outside them the command runs and
/// warns as a scenario does, with the unit a bare number was likely meant in (`--sigma-H 50` is
/// 50 Pa: "did you mean "50 MPa"?").
constexpr ParameterInfo stress_option =
    quantity_parameter("stress", Dimension::stress, "MPa", Range::non_negative(), Range::closed(1e3, 1e9), "a stress");
constexpr ParameterInfo radius_option =
    quantity_parameter("radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 1.0), "a radius");

double plausible_quantity(const std::string& option, const std::string& text, const ParameterInfo& p) {
  bool bare_number = false;
  const double value = quantity(option, text, p.dimension, &bare_number);
  if (value == 0.0) return value;  // zero in any unit (an unloaded axis)
  const std::size_t first = text.find_first_not_of(" \t"), last = text.find_last_not_of(" \t");
  const std::string given = text.substr(first, last - first + 1);  // nonempty: the text parsed
  if (const auto warning = plausibility_warning(p, given, bare_number, value))
    fmt::print(stderr, "dembreak: warning: {}: {}\n", option, *warning);
  return value;
}

double poisson_ratio(const std::string& text) {
  const double nu = quantity("--nu", text, Dimension::dimensionless);
  if (!(nu > -1.0 && nu < 0.5))
    throw InputError(fmt::format("--nu '{}': Poisson ratio must be in (-1, 0.5)", text));
  return nu;
}

/// MPa with six decimals (whole pascals). Rounding to pascals first, and adding +0.0 to turn −0
/// into 0, keeps round-off such as σ_rθ ≈ −1e-15 at the wall from printing as -0.000000.
std::string mpa(double pa) { return fmt::format("{:.6f}", (std::round(pa) + 0.0) * 1e-6); }

void print_kirsch(const KirschOptions& o) {
  KirschProblem p;
  p.sigma_H = plausible_quantity("--sigma-H", o.sigma_H, stress_option);
  p.sigma_h = plausible_quantity("--sigma-h", o.sigma_h, stress_option);
  p.sigma_v = plausible_quantity("--sigma-v", o.sigma_v, stress_option);
  p.poisson_ratio = poisson_ratio(o.nu);
  const double step = quantity("--theta-step", o.theta_step, Dimension::angle);
  if (!(step > 0.0 && step <= 180.0))
    throw InputError(fmt::format("--theta-step '{}': must be in (0, 180] degrees", o.theta_step));
  std::vector<double> radii;
  for (const std::string& text : o.r_over_a) {
    const double ratio = quantity("--r-over-a", text, Dimension::dimensionless);
    if (!(ratio >= 1.0))
      throw InputError(fmt::format("--r-over-a '{}': must be >= 1 (r = a is the wall)", text));
    radii.push_back(ratio);
  }
  if (radii.empty()) radii.push_back(1.0);

  // θ from 0 to 180° inclusive; the tolerance keeps 180 when the step divides it in floating point.
  const auto steps = static_cast<long>(std::floor(180.0 / step + 1e-9));
  std::string out = "theta_deg,r_over_a,srr_MPa,stt_MPa,srt_MPa,szz_MPa\n";
  for (const double ratio : radii)
    for (long k = 0; k <= steps; ++k) {
      const double theta_deg = static_cast<double>(k) * step;
      const CylindricalStress s = kirsch_stress(p, ratio, theta_deg * std::numbers::pi / 180.0);
      out += fmt::format("{:.10g},{:.10g},{},{},{},{}\n", theta_deg, ratio, mpa(s.rr), mpa(s.tt), mpa(s.rt), mpa(s.zz));
    }
  std::fputs(out.c_str(), stdout);
}

void print_risnes(const RisnesOptions& o) {
  RisnesProblem p;
  p.inner_radius = plausible_quantity("--inner-radius", o.inner_radius, radius_option);
  if (!(p.inner_radius > 0.0)) throw InputError(fmt::format("--inner-radius '{}': must be > 0", o.inner_radius));
  p.outer_radius = plausible_quantity("--outer-radius", o.outer_radius, radius_option);
  if (!(p.outer_radius > p.inner_radius))
    throw InputError(fmt::format("--outer-radius '{}': must be greater than --inner-radius ({} mm)", o.outer_radius,
                                 p.inner_radius * 1e3));
  p.cohesion = plausible_quantity("--cohesion", o.cohesion, stress_option);
  if (!(p.cohesion > 0.0)) throw InputError(fmt::format("--cohesion '{}': must be > 0", o.cohesion));
  p.friction_angle = quantity("--friction-angle", o.friction_angle, Dimension::angle);
  if (!(p.friction_angle > 0.0 && p.friction_angle < 90.0))
    throw InputError(fmt::format("--friction-angle '{}': must be in (0, 90) degrees", o.friction_angle));
  p.poisson_ratio = poisson_ratio(o.nu);
  p.outer_stress = plausible_quantity("--outer-stress", o.outer_stress, stress_option);
  if (!(p.outer_stress >= 0.0)) throw InputError(fmt::format("--outer-stress '{}': must be >= 0", o.outer_stress));
  const double collapse = risnes_collapse_stress(p);
  if (p.outer_stress > collapse)
    throw InputError(fmt::format("--outer-stress '{}': above the collapse load {:.6g} MPa of this cylinder "
                                 "(the whole wall would be plastic)",
                                 o.outer_stress, collapse * 1e-6));
  if (o.points < 2) throw InputError(fmt::format("--points '{}': must be at least 2", o.points));

  const RisnesCylinder cylinder(p);
  if (o.plastic_radius_only) {
    std::fputs(fmt::format("{:.6f}\n", cylinder.plastic_radius() * 1e3).c_str(), stdout);
    return;
  }
  std::string out = "r_mm,sr_MPa,st_MPa,sz_MPa\n";
  for (int k = 0; k < o.points; ++k) {
    // std::lerp is exact at t = 1, so the last row sits on R_o.
    const double r = std::lerp(p.inner_radius, p.outer_radius, static_cast<double>(k) / (o.points - 1));
    const AxisymmetricStress s = cylinder.stress(r);
    out += fmt::format("{:.6f},{},{},{}\n", r * 1e3, mpa(s.r), mpa(s.theta), mpa(s.z));
  }
  std::fputs(out.c_str(), stdout);
}

/// Runs a subcommand inside CLI11's parse: main's handlers are not around it, so map the errors
/// to main's exit codes here (InputError → 2) and end the parse silently with that code.
template <typename F>
void run_reporting_errors(F&& body) {
  try {
    body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "dembreak: error: %s\n", e.what());
    throw CLI::RuntimeError(2);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dembreak: internal error: %s\n", e.what());
    throw CLI::RuntimeError(1);
  }
}

}  // namespace

void add_analytic_command(CLI::App& app) {
  auto* analytic = app.add_subcommand("analytic", "print closed-form reference solutions as CSV (docs/model.md §8)");
  analytic->require_subcommand(1);
  const char* units_note = "number in SI or a string with a unit";

  auto ko = std::make_shared<KirschOptions>();
  auto* kirsch = analytic->add_subcommand(
      "kirsch", "Kirsch/Zoback stresses around a vertical hole, MPa, compression positive (docs/model.md §8a)");
  kirsch->add_option("--sigma-H", ko->sigma_H, fmt::format("far-field stress along x ({})", units_note))->required();
  kirsch->add_option("--sigma-h", ko->sigma_h, fmt::format("far-field stress along y ({})", units_note))->required();
  kirsch->add_option("--sigma-v", ko->sigma_v, fmt::format("far-field stress along z ({})", units_note))->required();
  kirsch->add_option("--nu", ko->nu, "Poisson ratio")->required();
  kirsch->add_option("--r-over-a", ko->r_over_a, "radii r/a >= 1 (comma-separated or repeated; default: the wall)")
      ->delimiter(',');
  kirsch->add_option("--theta-step", ko->theta_step, "θ step from 0 to 180 (degrees)")->capture_default_str();
  kirsch->callback([ko] { run_reporting_errors([&] { print_kirsch(*ko); }); });

  auto ro = std::make_shared<RisnesOptions>();
  auto* risnes = analytic->add_subcommand(
      "risnes", "Risnes et al. (1982) Mohr-Coulomb thick-walled cylinder, plane strain (docs/model.md §8b)");
  risnes->add_option("--inner-radius", ro->inner_radius, fmt::format("hole radius ({})", units_note))->required();
  risnes->add_option("--outer-radius", ro->outer_radius, fmt::format("outer radius ({})", units_note))->required();
  risnes->add_option("--cohesion", ro->cohesion, fmt::format("Mohr-Coulomb cohesion ({})", units_note))->required();
  risnes->add_option("--friction-angle", ro->friction_angle, "Mohr-Coulomb friction angle (degrees)")->required();
  risnes->add_option("--nu", ro->nu, "Poisson ratio")->required();
  risnes->add_option("--outer-stress", ro->outer_stress, fmt::format("radial stress at the outer radius ({})", units_note))
      ->required();
  risnes->add_option("--points", ro->points, "rows from the inner to the outer radius")->capture_default_str();
  risnes->add_flag("--plastic-radius", ro->plastic_radius_only, "print only the plastic radius R_c in mm");
  risnes->callback([ro] { run_reporting_errors([&] { print_risnes(*ro); }); });
}

}  // namespace dembreak
