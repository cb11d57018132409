// The `friction` stage: one friction coefficient for every grain, and optionally every wall.
#include <algorithm>
#include <optional>

#include "io/ParameterReader.h"
#include "stage/StageParameters.h"
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

class FrictionStage final : public Stage {
 public:
  double friction = 0.0;
  std::optional<double> wall_friction;
  std::string type() const override { return "friction"; }
  nlohmann::json run(StageContext& ctx) override {
    std::fill(ctx.sim.particles.friction.begin(), ctx.sim.particles.friction.end(), friction);
    if (wall_friction)
      for (auto& w : ctx.sim.walls) w.friction = *wall_friction;
    nlohmann::json j{{"friction", friction}};
    if (wall_friction) j["wall_friction"] = *wall_friction;
    return j;
  }
};

constexpr std::array<Parameter<FrictionStage>, 1> friction_parameters{{
    {required(number_parameter("friction", Range::non_negative(), Range::closed(0.0, 2.0),
                               "every ball's μ from now on (the study's 0.5 after bonding)")),
     &FrictionStage::friction},
}};
constexpr std::array<ParameterInfo, 1> friction_wall_parameters{{
    default_from(number_parameter("wall_friction", Range::non_negative(), Range::closed(0.0, 2.0), "every wall's μ_w"),
                 "unchanged"),
}};

}  // namespace

std::unique_ptr<Stage> make_friction_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<FrictionStage>();
  ParameterReader(cfg, friction_parameters, *s)("friction");
  s->wall_friction = read_parameter_if_given(cfg, friction_wall_parameters[0]);
  return s;
}

void describe_friction_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`friction`", friction_parameters);
  describe_parameters(rows, "`friction`", friction_wall_parameters);
}

}  // namespace dembreak
