// The `strain_cell` stage: a periodic cell strained at constant rates for a number of cycles.
#include <fmt/format.h>

#include <algorithm>

#include "io/ParameterReader.h"
#include "stage/Progress.h"
#include "stage/StageParameters.h"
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

constexpr std::array<Parameter<StrainCellStage>, 2> strain_cell_parameters{{
    {required(vector_parameter("compression_rate", Dimension::rate, "1/s", {}, Range::closed(-1e3, 1e3),
                               "−(dL/dt)/L0 of each axis, compression positive; non-zero only on periodic axes …")),
     &StrainCellStage::compression_rate},
    {required(count_parameter("steps", Range::closed(0.0, static_cast<double>(max_stage_steps)), Range::closed(0.0, 1e9),
                              "… for this many cycles")),
     &StrainCellStage::steps},
}};

}  // namespace

std::unique_ptr<Stage> make_strain_cell_stage(Config& cfg, const StageSetting& setting) {
  const Simulation& sim = setting.sim;
  auto s = std::make_unique<StrainCellStage>();
  ParameterReader read(cfg, strain_cell_parameters, *s);
  read.vector("compression_rate");
  for (int k = 0; k < 3; ++k)
    if (s->compression_rate[k] != 0.0 && !sim.domain.periodic[k])
      cfg.fail("compression_rate", fmt::format("axis {} is not periodic (domain.periodic)", "xyz"[k]));
  read("steps");
  return s;
}

void describe_strain_cell_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`strain_cell`", strain_cell_parameters);
}

}  // namespace dembreak
