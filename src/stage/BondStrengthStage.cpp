// The `bond_strength` stage: the strengths of the intact bonds set or scaled, and bond failure
// switched on or off.
#include <optional>

#include "io/ParameterReader.h"
#include "stage/StageParameters.h"
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

/// Sets or scales the strengths of the intact bonds (e.g. unbreakable bonds for an elastic
/// verification, docs/model.md §10.1).
class BondStrengthStage final : public Stage {
 public:
  double factor = 1.0;
  std::optional<double> tensile, shear;
  std::optional<bool> failure;  ///< bond failure on or off (a control run without it); absent: unchanged
  std::string type() const override { return "bond_strength"; }
  nlohmann::json run(StageContext& ctx) override {
    if (failure) ctx.sim.bonds.failure_enabled = *failure;
    std::size_t n = 0;
    BondStore& bonds = ctx.sim.bonds;
    for (std::size_t k = 0; k < bonds.size(); ++k) {
      if (bonds.state[k] != BondState::intact) continue;
      bonds.tensile_strength[k] = tensile ? *tensile : bonds.tensile_strength[k] * factor;
      bonds.cohesion[k] = shear ? *shear : bonds.cohesion[k] * factor;
      ++n;
    }
    return {{"bonds", n}, {"failure", ctx.sim.bonds.failure_enabled}};
  }
};

constexpr std::array<Parameter<BondStrengthStage>, 1> bond_strength_parameters{{
    {number_parameter("factor", Range::positive(), Range::closed(1e-3, 1e3),
                      "every intact bond's σ̄_c and c̄ are multiplied by this …"),
     &BondStrengthStage::factor},
}};
constexpr std::array<ParameterInfo, 2> bond_strength_optional_parameters{{
    default_from(quantity_parameter("tensile_strength", Dimension::stress, "MPa", Range::non_negative(),
                                    Range::closed(1e3, 1e10), "… or set to this σ̄_c"),
                 "unchanged"),
    default_from(quantity_parameter("shear_strength", Dimension::stress, "MPa", Range::non_negative(),
                                    Range::closed(1e3, 1e10), "… and this c̄"),
                 "unchanged"),
}};

}  // namespace

std::unique_ptr<Stage> make_bond_strength_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<BondStrengthStage>();
  ParameterReader(cfg, bond_strength_parameters, *s)("factor");
  s->tensile = read_parameter_if_given(cfg, bond_strength_optional_parameters[0]);
  s->shear = read_parameter_if_given(cfg, bond_strength_optional_parameters[1]);
  if (cfg.has("failure")) s->failure = cfg.boolean("failure", true);
  return s;
}

void describe_bond_strength_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`bond_strength`", bond_strength_parameters);
  describe_parameters(rows, "`bond_strength`", bond_strength_optional_parameters);
}

}  // namespace dembreak
