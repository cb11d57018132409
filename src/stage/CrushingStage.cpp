// The `crushing` stage: grain crushing (docs/model.md §6) switched on or off from this stage on.
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

/// Switches crushing on or off from this stage on (a control run without crushing, docs/model.md §9
/// step 2); the strengths are drawn when it is first on (CrushingModel::assign_strengths).
class CrushingStage final : public Stage {
 public:
  bool enabled = true;
  std::string type() const override { return "crushing"; }
  nlohmann::json run(StageContext& ctx) override {
    ctx.sim.crushing.settings.enabled = enabled;
    return {{"enabled", enabled}, {"crushed_so_far", ctx.sim.crushing.events.size()}};
  }
};

}  // namespace

std::unique_ptr<Stage> make_crushing_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<CrushingStage>();
  s->enabled = cfg.boolean("enabled", true);
  return s;
}

}  // namespace dembreak
