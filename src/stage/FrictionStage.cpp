// The `friction` stage: one friction coefficient for every grain, and optionally every wall.
#include <algorithm>
#include <optional>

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

}  // namespace

std::unique_ptr<Stage> make_friction_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<FrictionStage>();
  s->friction = cfg.number("friction", std::nullopt, Range::non_negative());
  if (cfg.has("wall_friction")) s->wall_friction = cfg.number("wall_friction", std::nullopt, Range::non_negative());
  return s;
}

}  // namespace dembreak
