// The `strain_cell` stage: a periodic cell strained at constant rates for a number of cycles.
#include <fmt/format.h>

#include <algorithm>

#include "stage/Progress.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

class StrainCellStage final : public Stage {
 public:
  Vec3 compression_rate{};
  std::uint64_t steps = 0;
  std::string type() const override { return "strain_cell"; }
  nlohmann::json run(StageContext& ctx) override {
    Simulation& sim = ctx.sim;
    if (!ctx.resumed) sim.domain.initial_length = sim.domain.length();
    sim.domain.compression_rate = compression_rate;
    ctx.progress.begin_stage(ctx.stage_name, steps);
    const std::uint64_t done = run_cycles(ctx, steps - std::min(steps, ctx.stage_cycles), 0.0);
    ctx.progress.end_stage();
    sim.domain.compression_rate = Vec3{};
    const Vec3 len = sim.domain.length();
    return {{"cycles", done}, {"cell_length_m", {len.x, len.y, len.z}}};
  }
};

}  // namespace

std::unique_ptr<Stage> make_strain_cell_stage(Config& cfg, const StageSetting& setting) {
  const Simulation& sim = setting.sim;
  auto s = std::make_unique<StrainCellStage>();
  s->compression_rate = cfg.vec3("compression_rate", Dimension::rate, std::nullopt);
  for (int k = 0; k < 3; ++k)
    if (s->compression_rate[k] != 0.0 && !sim.domain.periodic[k])
      cfg.fail("compression_rate", fmt::format("axis {} is not periodic (domain.periodic)", "xyz"[k]));
  s->steps = static_cast<std::uint64_t>(cfg.integer("steps", std::nullopt, 0, max_stage_steps));
  return s;
}

}  // namespace dembreak
