// The `cycle` stage: a number of cycles, or until R_unb falls below a ratio (docs/model.md §5.5).
#include <algorithm>

#include "io/ParameterReader.h"
#include "stage/Progress.h"
#include "stage/StageParameters.h"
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

constexpr std::array<Parameter<CycleStage>, 2> cycle_parameters{{
    {required(count_parameter("steps", Range::closed(0.0, static_cast<double>(max_stage_steps)), Range::closed(0.0, 1e9),
                              "cycles to run …")),
     &CycleStage::steps},
    {number_parameter("until_ratio", Range::non_negative(), Range::closed(0.0, 0.1),
                      "… or fewer, once R_unb falls below this (0 = off)"),
     &CycleStage::until_ratio},
}};

}  // namespace

std::unique_ptr<Stage> make_cycle_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<CycleStage>();
  ParameterReader read(cfg, cycle_parameters, *s);
  read("steps");
  read("until_ratio");
  return s;
}

void describe_cycle_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`cycle`", cycle_parameters);
}

}  // namespace dembreak
