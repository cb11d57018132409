// The `servo` stage: wall targets ramped and held by the servo (docs/model.md §4.4, §5.1 step 8), cycled
// to equilibrium.
#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "core/Error.h"
#include "io/ParameterReader.h"
#include "stage/Progress.h"
#include "stage/StageParameters.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

nlohmann::json wall_report(const Simulation& sim) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t k = 0; k < sim.walls.size(); ++k) {
    const Wall& w = sim.walls[k];
    nlohmann::json e{{"stress_Pa", sim.wall_stress(k)}};
    if (w.servo.active) e["target_Pa"] = w.servo.ramp_end;
    j[w.name] = e;
  }
  return j;
}

class ServoStage final : public Stage {
 public:
  struct Target {
    std::size_t wall;
    double stress;
  };
  std::vector<Target> targets;
  std::vector<std::size_t> fixed;
  ServoControl gains;  ///< ramp_cycles, relaxation, max_step_fraction, max_speed (servo_parameters)
  bool hold = true;
  EquilibriumCriteria eq;

  std::string type() const override { return "servo"; }
  nlohmann::json run(StageContext& ctx) override {
    Simulation& sim = ctx.sim;
    if (!ctx.resumed) {
      if (sim.dt <= 0.0) sim.update_time_step();
      for (const std::size_t w : fixed) {
        sim.walls[w].servo.active = false;
        sim.walls[w].velocity = 0.0;
      }
      for (const Target& t : targets) {
        Wall& wall = sim.walls[t.wall];
        // The ramp starts from the current target if the wall is already servoed, otherwise from
        // the stress it carries now, so that loading is a proportional path (docs/model.md §5.1 step 8).
        const double from = wall.servo.active ? wall.servo.target : sim.wall_stress(t.wall);
        wall.servo.relaxation = gains.relaxation;
        wall.servo.max_step_fraction = gains.max_step_fraction;
        wall.servo.max_speed = gains.max_speed;
        wall.servo.start_ramp(from, t.stress, gains.ramp_cycles);
      }
    }
    ctx.progress.begin_stage(ctx.stage_name, gains.ramp_cycles);
    const std::uint64_t cycles = equilibrate(ctx, eq, 0);
    ctx.progress.end_stage();
    nlohmann::json report{{"cycles", cycles}, {"unbalanced_ratio", sim.unbalanced_force_ratio()},
                          {"walls", wall_report(sim)}};
    if (!hold)
      for (const Target& t : targets) {
        sim.walls[t.wall].servo.active = false;
        sim.walls[t.wall].velocity = 0.0;
      }
    return report;
  }
};

}  // namespace

std::unique_ptr<Stage> make_servo_stage(Config& cfg, const StageSetting& setting) {
  const Simulation& sim = setting.sim;
  auto s = std::make_unique<ServoStage>();
  Config t = cfg.table("targets");
  std::vector<int> seen(sim.walls.size(), 0);
  std::vector<std::string> owner(sim.walls.size());
  for (const std::string& key : t.keys()) {
    std::vector<std::size_t> members;
    if (key == "all") {
      for (std::size_t w = 0; w < sim.walls.size(); ++w) members.push_back(w);
    } else if (key == "x" || key == "y" || key == "z") {
      const int axis = key[0] - 'x';
      for (std::size_t w = 0; w < sim.walls.size(); ++w)
        if (sim.walls[w].is_plane() && std::abs(sim.walls[w].normal[axis]) > 1.0 - 1e-12) members.push_back(w);
    } else {
      try {
        members.push_back(sim.wall_index(key));
      } catch (const InputError& e) {
        t.fail(key, fmt::format("{}; targets are wall names or the groups all, x, y, z", e.what()));
      }
    }
    if (members.empty()) t.fail(key, "no wall belongs to this group");
    const double stress = read_parameter(t, key, servo_target_parameter, std::nullopt);
    for (const std::size_t w : members) {
      if (seen[w]) t.fail(key, fmt::format("wall '{}' is already targeted by '{}'", sim.walls[w].name, owner[w]));
      seen[w] = 1;
      owner[w] = key;
      s->targets.push_back({w, stress});
    }
  }
  t.finish();
  for (const std::string& name : cfg.string_list("fixed", {})) {
    std::size_t w = 0;
    try {
      w = sim.wall_index(name);
    } catch (const InputError& e) {
      cfg.fail("fixed", e.what());
    }
    if (seen[w]) cfg.fail("fixed", fmt::format("wall '{}' is both fixed and a servo target", name));
    s->fixed.push_back(w);
  }
  if (s->targets.empty()) cfg.fail("targets", "give at least one target stress, e.g. targets = { all = \"0.2 MPa\" }");
  ParameterReader read(cfg, servo_parameters, s->gains);
  read("ramp_cycles");
  read("relaxation");
  read("max_step_fraction");
  read("max_speed");
  s->hold = cfg.boolean("hold", true);
  s->eq = read_equilibrium(cfg, s->gains.ramp_cycles + 200'000);
  return s;
}

}  // namespace dembreak
