// The `expand` stage: radius expansion in equal ratios (docs/model.md §5.1 step 3).
#include <algorithm>
#include <array>
#include <cmath>

#include "io/ParameterReader.h"
#include "specimen/RandomPacking.h"
#include "stage/Progress.h"
#include "stage/StageParameters.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

class ExpandStage final : public Stage {
 public:
  double factor = 2.0;
  std::uint64_t cycles = 2000;
  std::uint64_t increments = 0;  ///< set by the parser (default: `cycles`)
  std::uint64_t settle_cycles = 0;
  std::string type() const override { return "expand"; }
  nlohmann::json run(StageContext& ctx) override {
    Simulation& sim = ctx.sim;
    const std::uint64_t n = std::clamp<std::uint64_t>(increments, 1, cycles);
    const double ratio = std::pow(factor, 1.0 / static_cast<double>(n));
    ctx.progress.begin_stage(ctx.stage_name, cycles + settle_cycles);
    // Increment k grows the radii at cycle k·cycles/n of the stage; a resumed stage skips the
    // increments it has already applied.
    for (std::uint64_t k = 0; k < n; ++k) {
      const std::uint64_t begin = k * cycles / n, end = (k + 1) * cycles / n;
      if (ctx.stage_cycles >= end) continue;
      if (ctx.stage_cycles <= begin) scale_radii(sim, ratio);
      run_cycles(ctx, end - std::max(begin, ctx.stage_cycles), 0.0);
    }
    run_cycles(ctx, cycles + settle_cycles - std::max(cycles, ctx.stage_cycles), 0.0);
    ctx.progress.end_stage();
    return {{"factor", factor}, {"unbalanced_ratio", sim.unbalanced_force_ratio()}};
  }
};

/// The expand stage's parameters (docs/model.md §5.1 step 3), described once: the defaults are
/// ExpandStage's initializers.
constexpr std::array<Parameter<ExpandStage>, 4> expand_parameters{{
    {number_parameter("factor", {1.0, 10.0, true, false}, Range::closed(1.01, 4.0),
                      "every radius grows by this factor, in `increments` equal ratios"),
     &ExpandStage::factor},
    {count_parameter("cycles", Range::closed(1.0, 1099511627776.0), Range::closed(1.0, 1e7),
                     "over this many cycles"),
     &ExpandStage::cycles},
    {default_from(count_parameter("increments", Range::closed(1.0, 1099511627776.0), Range::closed(1.0, 1e7),
                                  "radius increments (at most one per cycle)"),
                  "`cycles`"),
     &ExpandStage::increments},
    {count_parameter("settle_cycles", Range::closed(0.0, 1099511627776.0), Range::closed(0.0, 1e7),
                     "cycles after the last increment"),
     &ExpandStage::settle_cycles},
}};

}  // namespace

std::unique_ptr<Stage> make_expand_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<ExpandStage>();
  ParameterReader read(cfg, expand_parameters, *s);
  read("factor");
  read("cycles");
  read("increments", static_cast<double>(s->cycles));
  read("settle_cycles");
  return s;
}

void describe_expand_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`expand`", expand_parameters);
}

}  // namespace dembreak
