// The `move_wall` stage: a wall driven at a constant velocity for a number of cycles.
#include <fmt/format.h>

#include <algorithm>

#include "core/Error.h"
#include "io/ParameterReader.h"
#include "stage/Progress.h"
#include "stage/StageParameters.h"
#include "stage/StageProgress.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

class MoveWallStage final : public Stage {
 public:
  std::string wall;
  double velocity = 0.0;
  std::uint64_t steps = 0;
  std::string type() const override { return "move_wall"; }
  nlohmann::json run(StageContext& ctx) override {
    Simulation& sim = ctx.sim;
    const std::size_t w = sim.wall_index(wall);
    // Refuse a motion that would carry the wall through its opposite (walls that cross).
    if (sim.dt <= 0.0) sim.update_time_step();
    const std::uint64_t remaining = steps - std::min(steps, ctx.stage_cycles);
    const double travel = velocity * sim.dt * static_cast<double>(remaining) * 1.05;
    for (std::size_t o = 0; o < sim.walls.size(); ++o) {
      if (o == w || dot(sim.walls[o].normal, sim.walls[w].normal) > -1.0 + 1e-9) continue;
      const double gap = dot(sim.walls[o].point - sim.walls[w].point, sim.walls[w].normal);
      if (travel >= gap)
        throw InputError(fmt::format(
            "stage '{}': moving wall '{}' at {} m/s for {} steps would carry it {:.4g} m, past the opposite wall "
            "'{}' {:.4g} m away; reduce velocity or steps",
            name, wall, velocity, steps, travel / 1.05, sim.walls[o].name, gap));
    }
    sim.walls[w].servo.active = false;
    sim.walls[w].velocity = velocity;
    // A resumed stage measures from where the wall stood when the stage began (a checkpoint of a
    // format before the record began it where it resumed).
    MoveWallProgress progress = ctx.stage_state.load<MoveWallProgress>();
    if (!progress.begun) {
      const Vec3 p = sim.walls[w].point;
      progress = {.begun = true, .start_x = p.x, .start_y = p.y, .start_z = p.z};
      ctx.stage_state.store(progress);
    }
    const Vec3 start{progress.start_x, progress.start_y, progress.start_z};
    ctx.progress.begin_stage(ctx.stage_name, steps);
    run_cycles(ctx, remaining, 0.0);
    ctx.progress.end_stage();
    sim.walls[w].velocity = 0.0;
    return {{"cycles", ctx.stage_cycles},
            {"displacement_m", dot(sim.walls[w].point - start, sim.walls[w].normal)},
            {"wall_stress_Pa", sim.wall_stress(w)}};
  }
};

constexpr std::array<Parameter<MoveWallStage>, 2> move_wall_parameters{{
    {required(quantity_parameter("velocity", Dimension::velocity, "m/s", {}, Range::closed(-10.0, 10.0),
                                 "the wall's speed along its inward normal (positive moves into the specimen) …")),
     &MoveWallStage::velocity},
    {required(count_parameter("steps", Range::closed(0.0, static_cast<double>(max_stage_steps)), Range::closed(0.0, 1e9),
                              "… for this many cycles; refused if it would cross a facing wall")),
     &MoveWallStage::steps},
}};

}  // namespace

std::unique_ptr<Stage> make_move_wall_stage(Config& cfg, const StageSetting& setting) {
  const Simulation& sim = setting.sim;
  auto s = std::make_unique<MoveWallStage>();
  s->wall = cfg.string("wall", std::nullopt);
  try {
    (void)sim.wall_index(s->wall);
  } catch (const InputError& e) {
    cfg.fail("wall", e.what());
  }
  ParameterReader read(cfg, move_wall_parameters, *s);
  read("velocity");
  read("steps");
  return s;
}

void describe_move_wall_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`move_wall`", move_wall_parameters);
}

}  // namespace dembreak
