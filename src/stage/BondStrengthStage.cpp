// The `bond_strength` stage: the strengths of the intact bonds set or scaled, and bond failure
// switched on or off.
#include <optional>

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

}  // namespace

std::unique_ptr<Stage> make_bond_strength_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<BondStrengthStage>();
  s->factor = cfg.number("factor", 1.0, Range::positive());
  if (cfg.has("tensile_strength"))
    s->tensile = cfg.quantity("tensile_strength", Dimension::stress, std::nullopt, Range::non_negative());
  if (cfg.has("shear_strength"))
    s->shear = cfg.quantity("shear_strength", Dimension::stress, std::nullopt, Range::non_negative());
  if (cfg.has("failure")) s->failure = cfg.boolean("failure", true);
  return s;
}

}  // namespace dembreak
