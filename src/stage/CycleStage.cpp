// The `cycle` stage: a number of cycles, or until R_unb falls below a ratio (docs/model.md §5.5).
#include <algorithm>

#include "stage/Progress.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

class CycleStage final : public Stage {
 public:
  std::uint64_t steps = 0;
  double until_ratio = 0.0;
  std::string type() const override { return "cycle"; }
  nlohmann::json run(StageContext& ctx) override {
    ctx.progress.begin_stage(ctx.stage_name, steps);
    run_cycles(ctx, steps - std::min(steps, ctx.stage_cycles), until_ratio);
    ctx.progress.end_stage();
    const double ratio = ctx.sim.unbalanced_force_ratio();
    nlohmann::json j{{"cycles", ctx.stage_cycles}, {"unbalanced_ratio", ratio}};
    if (until_ratio > 0.0) j["reached_ratio"] = ratio < until_ratio;
    return j;
  }
};

}  // namespace

std::unique_ptr<Stage> make_cycle_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<CycleStage>();
  s->steps = static_cast<std::uint64_t>(cfg.integer("steps", std::nullopt, 0, max_stage_steps));
  s->until_ratio = cfg.number("until_ratio", 0.0, Range::non_negative());
  return s;
}

}  // namespace dembreak
