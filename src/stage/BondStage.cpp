// The `bond` stage: parallel bonds installed between touching grains (docs/model.md §5.1 step 6), with
// strengths and radius multipliers drawn per bond.
#include <fmt/format.h>

#include <optional>
#include <string_view>

#include "core/Distribution.h"
#include "io/ParameterReader.h"
#include "specimen/BondInstaller.h"
#include "specimen/SpecimenParameters.h"
#include "stage/StageParameters.h"
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

/// The values drawn per bond: each a number, or a table drawing it per bond (read_distribution).
constexpr std::array<ParameterInfo, 3> bond_strength_distribution_parameters{{
    required(quantity_parameter("tensile_strength", Dimension::stress, "MPa", Range::non_negative(),
                                Range::closed(1e3, 1e10),
                                "σ̄_c (§2.4): a value, or {distribution = \"constant\" | \"uniform\" | \"normal\" | "
                                "\"weibull\", value | min, max | mean, sd | mean, modulus} drawn per bond")),
    required(quantity_parameter("shear_strength", Dimension::stress, "MPa", Range::non_negative(),
                                Range::closed(1e3, 1e10), "c̄, the cohesion of c̄ + σ̄ tan φ̄: the same forms")),
    default_from(number_parameter("radius_multiplier", Range::closed(0.0, 1.0), Range::closed(0.0, 1.0),
                                  "λ̄: R̄ = λ̄ min(R_A, R_B) (§2.1); a value in (0, 1] or a `constant` or `uniform` "
                                  "table within [0, 1]"),
                 "uniform on [0, 1]"),
}};
constexpr double default_weibull_modulus = 3.0;
constexpr ParameterInfo weibull_modulus_parameter =
    number_parameter("modulus", Range::positive(), Range::closed(1.0, 20.0), "m of a `weibull` distribution");

class BondStage final : public Stage {
 public:
  BondSettings settings;
  std::string type() const override { return "bond"; }
  nlohmann::json run(StageContext& ctx) override {
    const BondInstallReport r = install_bonds(ctx.sim, settings, ctx.rng);
    ctx.sim.update_time_step();
    return {{"eligible_contacts", r.eligible}, {"bonds_installed", r.installed}};
  }
};

/// A value drawn per bond: a number or quantity (constant), or a table
/// {distribution = "constant"|"uniform"|"normal"|"weibull", value | min, max | mean, sd | mean, modulus},
/// each value in `p`'s ranges (sd: ≥ 0; a Weibull mean: > 0).
Distribution read_distribution(Config& cfg, const ParameterInfo& p) {
  if (!cfg.is_table(p.key)) return Distribution::constant(read_parameter(cfg, p, std::nullopt));
  Config t = cfg.table(p.key);
  const auto value = [&](std::string_view key, Range hard, Range plausible) {
    ParameterInfo q = p;
    q.hard = hard;
    q.plausible = plausible;
    return read_parameter(t, key, q, std::nullopt);
  };
  Distribution d;
  const std::string kind = t.choice("distribution", std::nullopt, {"constant", "uniform", "normal", "weibull"});
  if (kind == "constant") {
    d = Distribution::constant(value("value", p.hard, p.plausible));
  } else if (kind == "uniform") {
    d.kind = Distribution::Kind::uniform;
    d.a = value("min", p.hard, p.plausible);
    d.b = value("max", p.hard, p.plausible);
    if (!(d.b > d.a)) t.fail("max", fmt::format("{} must exceed min = {}", d.b, d.a));
  } else if (kind == "normal") {
    d.kind = Distribution::Kind::normal;
    d.a = value("mean", p.hard, p.plausible);
    // A spread of 0 is the constant law.
    d.b = value("sd", Range::non_negative(), Range::closed(0.0, p.plausible.hi));
  } else {
    d.kind = Distribution::Kind::weibull;
    d.a = value("mean", Range::positive(), p.plausible);
    d.b = read_parameter(t, weibull_modulus_parameter, default_weibull_modulus);
  }
  t.finish();
  return d;
}

}  // namespace

std::unique_ptr<Stage> make_bond_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<BondStage>();
  auto& b = s->settings;
  ParameterReader read(cfg, bond_parameters, b);
  read("fraction");
  read("gap_tolerance");
  read("cement_modulus");
  read("pb_kn_over_ks");
  read("moment_factor");
  read("friction_angle");
  b.tensile_strength = read_distribution(cfg, bond_strength_distribution_parameters[0]);
  b.cohesion = read_distribution(cfg, bond_strength_distribution_parameters[1]);
  if (cfg.is_table("radius_multiplier")) {
    b.radius_multiplier = read_distribution(cfg, bond_strength_distribution_parameters[2]);
    const auto& m = b.radius_multiplier;
    const bool ok = m.kind == Distribution::Kind::uniform    ? (m.a >= 0.0 && m.b <= 1.0)
                    : m.kind == Distribution::Kind::constant ? (m.a > 0.0 && m.a <= 1.0)
                                                             : false;
    if (!ok)
      cfg.fail("radius_multiplier",
               "must be a constant in (0, 1] or {distribution = \"uniform\", min, max} with 0 <= min < max <= 1");
  } else if (cfg.has("radius_multiplier")) {
    ParameterInfo constant = bond_strength_distribution_parameters[2];
    constant.hard.lo_open = true;
    b.radius_multiplier = Distribution::constant(read_parameter(cfg, constant, std::nullopt));
  } else {
    // Default [Paper]: λ̄ uniform on (0, 1] (docs/model.md §2.1).
    cfg.insert_default("radius_multiplier", toml::table{{"distribution", "uniform"}, {"min", 0.0}, {"max", 1.0}});
    b.radius_multiplier = Distribution{Distribution::Kind::uniform, 0.0, 1.0};
  }
  return s;
}

void describe_bond_distribution_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`bond`", bond_strength_distribution_parameters);
  rows.push_back({"`bond` (a `weibull` table)", weibull_modulus_parameter, default_weibull_modulus, std::nullopt});
}

}  // namespace dembreak
