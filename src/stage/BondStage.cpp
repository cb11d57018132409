// The `bond` stage: parallel bonds installed between touching grains (docs/model.md §5.1 step 6), with
// strengths and radius multipliers drawn per bond.
#include <fmt/format.h>

#include <optional>
#include <string_view>

#include "core/Distribution.h"
#include "io/ParameterReader.h"
#include "specimen/BondInstaller.h"
#include "specimen/SpecimenParameters.h"
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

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
/// {distribution = "constant"|"uniform"|"normal"|"weibull", value | min, max | mean, sd | mean, modulus}.
Distribution read_distribution(Config& cfg, std::string_view key, Dimension dim, std::optional<double> fallback,
                               Range range) {
  if (!cfg.is_table(key)) return Distribution::constant(cfg.quantity(key, dim, fallback, range));
  Config t = cfg.table(key);
  Distribution d;
  const std::string kind = t.choice("distribution", std::nullopt, {"constant", "uniform", "normal", "weibull"});
  if (kind == "constant") {
    d = Distribution::constant(t.quantity("value", dim, std::nullopt, range));
  } else if (kind == "uniform") {
    d.kind = Distribution::Kind::uniform;
    d.a = t.quantity("min", dim, std::nullopt, range);
    d.b = t.quantity("max", dim, std::nullopt, range);
    if (!(d.b > d.a)) t.fail("max", fmt::format("{} must exceed min = {}", d.b, d.a));
  } else if (kind == "normal") {
    d.kind = Distribution::Kind::normal;
    d.a = t.quantity("mean", dim, std::nullopt, range);
    d.b = t.quantity("sd", dim, std::nullopt, Range::non_negative());
  } else {
    d.kind = Distribution::Kind::weibull;
    d.a = t.quantity("mean", dim, std::nullopt, Range::positive());
    d.b = t.number("modulus", 3.0, Range::positive());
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
  b.tensile_strength =
      read_distribution(cfg, "tensile_strength", Dimension::stress, std::nullopt, Range::non_negative());
  b.cohesion = read_distribution(cfg, "shear_strength", Dimension::stress, std::nullopt, Range::non_negative());
  if (cfg.is_table("radius_multiplier")) {
    b.radius_multiplier =
        read_distribution(cfg, "radius_multiplier", Dimension::dimensionless, std::nullopt, {0.0, 1.0, false, false});
    const auto& m = b.radius_multiplier;
    const bool ok = m.kind == Distribution::Kind::uniform    ? (m.a >= 0.0 && m.b <= 1.0)
                    : m.kind == Distribution::Kind::constant ? (m.a > 0.0 && m.a <= 1.0)
                                                             : false;
    if (!ok)
      cfg.fail("radius_multiplier",
               "must be a constant in (0, 1] or {distribution = \"uniform\", min, max} with 0 <= min < max <= 1");
  } else if (cfg.has("radius_multiplier")) {
    b.radius_multiplier =
        Distribution::constant(cfg.number("radius_multiplier", std::nullopt, {0.0, 1.0, true, false}));
  } else {
    // Default [Paper]: λ̄ uniform on (0, 1] (docs/model.md §2.1).
    cfg.insert_default("radius_multiplier", toml::table{{"distribution", "uniform"}, {"min", 0.0}, {"max", 1.0}});
    b.radius_multiplier = Distribution{Distribution::Kind::uniform, 0.0, 1.0};
  }
  return s;
}

}  // namespace dembreak
