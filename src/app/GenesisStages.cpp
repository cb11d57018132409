// Stages of specimen genesis and loading (docs/model.md §5.1, §5.2): servo stress control of the
// walls, floater removal, friction assignment and checkpoints; balls placed one by one and balls
// held at a prescribed velocity and spin.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "app/Progress.h"
#include "app/StageProgress.h"
#include "app/StageParameters.h"
#include "app/Stages.h"
#include "core/Error.h"
#include "io/ParameterReader.h"
#include "region/Region.h"
#include "specimen/PlacedBalls.h"
#include "specimen/SpecimenMetrics.h"

namespace dembreak {

namespace {

/// σ_req met by every active servo wall: |σ_w − σ_req| ≤ tol σ_req (docs/model.md §4.4). A zero
/// target is met within tol × 1e-3 of the largest target. `worst` names the farthest wall.
bool servo_targets_met(const Simulation& sim, double tolerance, std::string* worst) {
  double largest = 0.0;
  for (const auto& w : sim.walls)
    if (w.servo.active) largest = std::max(largest, w.servo.ramp_end);
  bool met = true;
  double worst_excess = -1.0;
  for (std::size_t k = 0; k < sim.walls.size(); ++k) {
    const Wall& w = sim.walls[k];
    if (!w.servo.active) continue;
    const double allowed = tolerance * std::max(w.servo.ramp_end, 1e-3 * largest);
    const double miss = std::abs(sim.wall_stress(k) - w.servo.ramp_end);
    const double excess = allowed > 0.0 ? miss / allowed : (miss > 0.0 ? 1e300 : 0.0);
    if (excess > 1.0 || !w.servo.ramp_finished()) met = false;
    if (worst && excess > worst_excess) {
      worst_excess = excess;
      *worst = fmt::format("wall '{}' at {:.6g} MPa against {:.6g} MPa", w.name, sim.wall_stress(k) / 1e6,
                           w.servo.ramp_end / 1e6);
    }
  }
  return met;
}

std::string wall_stress_list(const Simulation& sim) {
  std::string out;
  for (std::size_t k = 0; k < sim.walls.size(); ++k)
    out += fmt::format("{}{} {:.6g} MPa", out.empty() ? "" : ", ", sim.walls[k].name, sim.wall_stress(k) / 1e6);
  return out;
}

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

}  // namespace

std::uint64_t equilibrate(StageContext& ctx, const EquilibriumCriteria& eq, std::uint64_t origin) {
  Simulation& sim = ctx.sim;
  for (;;) {
    const std::uint64_t used = ctx.stage_cycles - origin;
    // Checks fall on multiples of 100 stage cycles, so a resumed stage checks at the same steps;
    // a stage resumed from a checkpoint written on such a step (before that step's check) checks
    // first.
    if (used > 0 && ctx.stage_cycles % ratio_check_interval == 0 && servo_targets_met(sim, eq.tolerance, nullptr) &&
        sim.unbalanced_force_ratio() < eq.until_ratio)
      return used;
    if (used >= eq.max_cycles) {
      std::string worst;
      const bool met = servo_targets_met(sim, eq.tolerance, &worst);
      const double ratio = sim.unbalanced_force_ratio();
      std::string cause;
      if (!met) cause = fmt::format("servo target not reached ({}, tolerance {})", worst, eq.tolerance);
      if (ratio >= eq.until_ratio)
        cause += fmt::format("{}R_unb = {:.3g} is above until_ratio = {}", cause.empty() ? "" : "; ", ratio,
                             eq.until_ratio);
      throw SimulationError(fmt::format(
          "stage '{}': no equilibrium within max_cycles = {} ({}); reached: {}. Raise max_cycles, relax tolerance or "
          "until_ratio, or check the targets",
          ctx.stage_name, eq.max_cycles, cause, wall_stress_list(sim)));
    }
    const std::uint64_t to_check = ratio_check_interval - ctx.stage_cycles % ratio_check_interval;
    run_cycles(ctx, std::min(to_check, eq.max_cycles - used), 0.0);
  }
}

EquilibriumCriteria read_equilibrium(Config& cfg, std::uint64_t default_max_cycles) {
  EquilibriumCriteria eq;
  ParameterReader read(cfg, equilibrium_parameters, eq);
  read("tolerance");
  read("until_ratio");
  read("max_cycles", static_cast<double>(default_max_cycles));
  return eq;
}

namespace {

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

class RemoveFloatersStage final : public Stage {
 public:
  std::uint32_t min_contacts = 3;
  std::uint64_t max_passes = 3;
  std::uint64_t pass_cycles = 0;  ///< > 0: re-equilibrate each pass for exactly this many cycles
  double gap_tolerance = 0.0;     ///< pairs within this gap / smaller radius count as contacts
  EquilibriumCriteria eq;

  std::string type() const override { return "remove_floaters"; }
  nlohmann::json run(StageContext& ctx) override {
    Simulation& sim = ctx.sim;
    FloaterProgress removal = ctx.stage_state.load<FloaterProgress>();
    auto& pass = removal.passes_begun;
    auto& removed = removal.balls_removed;
    auto& origin = removal.pass_began_at;
    bool resuming = ctx.resumed && pass > 0;
    ctx.progress.begin_stage(ctx.stage_name, 0);
    std::size_t left_after_passes = 0;
    for (;;) {
      if (!resuming) {
        if (pass == max_passes) {
          // The passes are used up: delete what is left, and what that leaves short of
          // contacts, so that no ball with fewer than min_contacts remains.
          left_after_passes = prune_floaters(sim, min_contacts, true, gap_tolerance);
          removed += left_after_passes;
          break;
        }
        // One sweep per pass: re-equilibration gives the neighbours of a deleted ball the
        // chance to regain contacts before they are judged.
        const std::size_t n = prune_floaters(sim, min_contacts, false, gap_tolerance);
        removed += n;
        ++pass;
        if (n == 0) break;
        // Kept before the time step, which refuses a model left without balls (failed.ckpt).
        ctx.stage_state.store(removal);
        sim.update_time_step();
        origin = ctx.stage_cycles;
      }
      resuming = false;
      ctx.stage_state.store(removal);
      if (pass_cycles > 0)
        run_cycles(ctx, origin + pass_cycles - ctx.stage_cycles, 0.0);
      else
        equilibrate(ctx, eq, origin);
    }
    ctx.progress.end_stage();
    const auto count = contact_counts(sim, gap_tolerance);
    const std::uint32_t fewest = count.empty() ? 0 : *std::min_element(count.begin(), count.end());
    return {{"floaters_removed", removed},
            {"fewest_contacts_after", fewest},
            {"passes", pass},
            {"removed_after_last_pass", left_after_passes},
            {"cycles", ctx.stage_cycles},
            {"particles", sim.particles.size()},
            {"unbalanced_ratio", sim.unbalanced_force_ratio()}};
  }
};

/// The remove_floaters stage's numeric parameters (docs/model.md §5.1 step 5), described once:
/// the defaults are RemoveFloatersStage's initializers.
constexpr std::array<Parameter<RemoveFloatersStage>, 3> remove_floaters_parameters{{
    {count_parameter("max_passes", Range::closed(1.0, 1000.0), Range::closed(1.0, 100.0),
                     "passes of deletion and re-equilibration; after the last, what is left is removed"),
     &RemoveFloatersStage::max_passes},
    {count_parameter("pass_cycles", Range::closed(0.0, 1099511627776.0), Range::closed(0.0, 1e7),
                     "> 0: re-equilibrate each pass for exactly this many cycles (else to the criteria)"),
     &RemoveFloatersStage::pass_cycles},
    {number_parameter("gap_tolerance", Range::closed(0.0, 1.0), Range::closed(0.0, 0.1),
                      "pairs within this gap over the smaller radius count as contacts (§5.1 step 5: 0)"),
     &RemoveFloatersStage::gap_tolerance},
}};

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

/// Sets or scales the strengths of the intact bonds (e.g. unbreakable bonds for an elastic
/// verification, docs/model.md §10.1).
class BondStrengthStage final : public Stage {
 public:
  double factor = 1.0;
  std::optional<double> tensile, shear;
  std::optional<bool> failure;  ///< bond failure on or off (a control run without it); absent: unchanged
  std::string type() const override { return "bond_strength"; }
  nlohmann::json run(StageContext& ctx) override {
    if (failure) ctx.sim.bonds.failure_enabled = *failure;
    std::size_t n = 0;
    BondStore& bonds = ctx.sim.bonds;
    for (std::size_t k = 0; k < bonds.size(); ++k) {
      if (bonds.state[k] != BondState::intact) continue;
      bonds.tensile_strength[k] = tensile ? *tensile : bonds.tensile_strength[k] * factor;
      bonds.cohesion[k] = shear ? *shear : bonds.cohesion[k] * factor;
      ++n;
    }
    return {{"bonds", n}, {"failure", ctx.sim.bonds.failure_enabled}};
  }
};

class SaveStage final : public Stage {
 public:
  std::string file;
  std::string type() const override { return "save"; }
  nlohmann::json run(StageContext& ctx) override {
    const std::filesystem::path path = ctx.out_dir / file;  // an absolute `file` replaces out_dir
    nlohmann::json report{{"file", file}};  // as given: outputs must not depend on --out
    ctx.save_checkpoint(path, &report);
    return report;
  }
};

/// Balls at given positions with an initial velocity and spin (the velocity is v(−Δt/2),
/// docs/model.md §3.6), from an inline list or a CSV file.
class PlaceStage final : public Stage {
 public:
  std::vector<PlacedBall> balls;
  bool allow_overlap = false;
  /// The first stage places into the prototype model itself, so its placement is checked when
  /// the scenario is parsed; a later one only when it runs, after the stages before it.
  bool first_stage = false;

  std::string type() const override { return "place"; }
  double largest_radius() const override {
    double r = 0.0;
    for (const PlacedBall& b : balls) r = std::max(r, b.radius);
    return r;
  }
  void check_before_run(const Simulation& prototype, double) const override {
    if (!first_stage) return;
    if (const auto fault = placement_fault(prototype, balls, allow_overlap))
      throw InputError(fmt::format("stage '{}': {}", name, *fault));
  }
  nlohmann::json run(StageContext& ctx) override {
    if (const auto fault = placement_fault(ctx.sim, balls, allow_overlap))
      throw InputError(fmt::format("stage '{}': {}", name, *fault));
    const std::uint64_t first_id = ctx.sim.particles.next_id();
    place_balls(ctx.sim, balls);
    return {{"placed", balls.size()}, {"first_id", first_id}, {"last_id", first_id + balls.size() - 1}};
  }
};

/// Holds the selected balls at a prescribed velocity and spin (ParticleFlag::fixed_velocity: the
/// law of motion of docs/model.md §3.3 leaves them as they are), or releases them to move under
/// their forces from their current velocity and spin.
class PrescribeStage final : public Stage {
 public:
  enum class Selection { ids, id_range, box, sphere };
  Selection selection = Selection::ids;
  std::vector<std::uint64_t> ids;  ///< `ids`; `id_range` as {first, last}
  Vec3 lo{}, hi{};                 ///< box region (closed)
  SphereRegion sphere{};
  bool release = false;
  Vec3 velocity{}, spin{};

  std::string type() const override { return "prescribe"; }
  nlohmann::json run(StageContext& ctx) override {
    ParticleStore& p = ctx.sim.particles;
    std::vector<std::uint32_t> chosen;
    if (selection == Selection::ids || selection == Selection::id_range) {
      const std::vector<std::uint32_t> slot = ctx.sim.slot_of_id();
      const auto exists = [&](std::uint64_t id) {
        return id < slot.size() && slot[id] != std::numeric_limits<std::uint32_t>::max();
      };
      const auto missing = [&](std::uint64_t id, const std::string& key) {
        throw InputError(fmt::format(
            "stage '{}': {}: ball id {} does not exist (the model holds {} balls, ids up to {})", name, key, id,
            p.size(), p.next_id() == 0 ? 0 : p.next_id() - 1));
      };
      if (selection == Selection::ids) {
        for (const std::uint64_t id : ids) {
          if (!exists(id)) missing(id, "ids");
          chosen.push_back(slot[id]);
        }
      } else {
        for (std::uint64_t id = ids[0]; id <= ids[1]; ++id) {
          if (!exists(id)) missing(id, fmt::format("id_range = [{}, {}]", ids[0], ids[1]));
          chosen.push_back(slot[id]);
        }
      }
    } else {
      for (std::uint32_t i = 0; i < p.size(); ++i) {
        const Vec3& x = p.position[i];
        const bool inside = selection == Selection::sphere ? contains(Region{sphere}, x)
                                                           : (x.x >= lo.x && x.x <= hi.x && x.y >= lo.y &&
                                                              x.y <= hi.y && x.z >= lo.z && x.z <= hi.z);
        if (inside) chosen.push_back(i);
      }
      if (chosen.empty())
        throw InputError(fmt::format("stage '{}': region: no ball has its centre in the region (the model holds {} "
                                     "balls)",
                                     name, p.size()));
    }
    const auto fixed = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
    std::vector<std::uint64_t> chosen_ids;
    for (const std::uint32_t i : chosen) {
      if (release) {
        p.flags[i] = static_cast<std::uint8_t>(p.flags[i] & ~fixed);
      } else {
        p.flags[i] = static_cast<std::uint8_t>(p.flags[i] | fixed);
        p.velocity[i] = velocity;
        p.angular_velocity[i] = spin;
      }
      chosen_ids.push_back(p.id[i]);
    }
    std::sort(chosen_ids.begin(), chosen_ids.end());
    nlohmann::json report{{"balls", chosen_ids.size()}, {"released", release}};
    if (chosen_ids.size() <= 100) report["ids"] = chosen_ids;
    return report;
  }
};

}  // namespace

std::unique_ptr<Stage> make_genesis_stage(const std::string& type, Config& cfg, const Simulation& sim,
                                          const MaterialDefaults& material, std::size_t index) {
  if (type == "place") {
    auto s = std::make_unique<PlaceStage>();
    s->first_stage = index == 0;
    const double density = cfg.quantity("density", Dimension::density, material.density, Range::positive());
    const double friction = cfg.number("friction", material.friction, Range::non_negative());
    s->allow_overlap = cfg.boolean("allow_overlap", false);
    if (cfg.has("file") == cfg.has("balls"))
      cfg.fail(cfg.has("file") ? "file" : "balls",
               "give either balls = [{ position = [x, y, z], radius = \"1 mm\" }, ...] or file = \"balls.csv\", "
               "not both");
    if (cfg.has("file")) {
      // Relative to the scenario file (from --set: the working directory), as every input path.
      const std::string file = cfg.input_path("file", std::nullopt);
      try {
        s->balls = read_placed_balls(file, density, friction);
      } catch (const InputError& e) {
        cfg.fail("file", e.what());
      }
    } else {
      std::vector<Config> tables = cfg.array_of_tables("balls");
      if (tables.empty()) cfg.fail("balls", "is empty: give at least one ball");
      for (std::size_t k = 0; k < tables.size(); ++k) {
        Config& b = tables[k];
        PlacedBall ball;
        ball.position = b.vec3("position", Dimension::length, std::nullopt);
        ball.radius = b.quantity("radius", Dimension::length, std::nullopt, Range::positive());
        ball.velocity = b.vec3("velocity", Dimension::velocity, Vec3{});
        ball.spin = b.vec3("spin", Dimension::rate, Vec3{});
        ball.density = b.quantity("density", Dimension::density, density, Range::positive());
        ball.friction = b.number("friction", friction, Range::non_negative());
        ball.origin = cfg.key_path(fmt::format("balls.{}", k));
        b.finish();
        s->balls.push_back(std::move(ball));
      }
    }
    return s;
  }
  if (type == "prescribe") {
    auto s = std::make_unique<PrescribeStage>();
    const int given = cfg.has("ids") + cfg.has("id_range") + cfg.has("region");
    if (given != 1)
      cfg.fail(cfg.has("id_range") ? "id_range" : cfg.has("region") ? "region" : "ids",
               "select the balls by exactly one of ids = [...], id_range = [first, last] or region = { ... }");
    constexpr std::int64_t max_id = std::int64_t{1} << 53;
    if (cfg.has("ids")) {
      for (const std::int64_t id : cfg.integer_list("ids", 0, max_id)) s->ids.push_back(static_cast<std::uint64_t>(id));
      std::sort(s->ids.begin(), s->ids.end());
      s->ids.erase(std::unique(s->ids.begin(), s->ids.end()), s->ids.end());
    } else if (cfg.has("id_range")) {
      s->selection = PrescribeStage::Selection::id_range;
      const std::vector<std::int64_t> range = cfg.integer_list("id_range", 0, max_id);
      if (range.size() != 2 || range[1] < range[0])
        cfg.fail("id_range", "expected [first, last] with first <= last");
      s->ids = {static_cast<std::uint64_t>(range[0]), static_cast<std::uint64_t>(range[1])};
    } else {
      Config r = cfg.table("region");
      if (r.choice("type", "box", {"box", "sphere"}) == "box") {
        s->selection = PrescribeStage::Selection::box;
        s->lo = r.vec3("lo", Dimension::length, std::nullopt);
        s->hi = r.vec3("hi", Dimension::length, std::nullopt);
        for (int k = 0; k < 3; ++k)
          if (!(s->hi[k] >= s->lo[k]))
            r.fail("hi", fmt::format("must not be below lo on axis {} ({} < {})", "xyz"[k], s->hi[k], s->lo[k]));
      } else {
        s->selection = PrescribeStage::Selection::sphere;
        s->sphere.centre = r.vec3("centre", Dimension::length, std::nullopt);
        s->sphere.radius = r.quantity("radius", Dimension::length, std::nullopt, Range::positive());
      }
      r.finish();
    }
    s->release = cfg.boolean("release", false);
    if (s->release) {
      if (cfg.has("velocity") || cfg.has("spin"))
        cfg.fail(cfg.has("velocity") ? "velocity" : "spin",
                 "a released ball moves on from its current velocity and spin; drop this key or release = true");
    } else {
      s->velocity = cfg.vec3("velocity", Dimension::velocity, Vec3{});
      s->spin = cfg.vec3("spin", Dimension::rate, Vec3{});
    }
    return s;
  }

  if (type == "servo") {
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
  if (type == "remove_floaters") {
    auto s = std::make_unique<RemoveFloatersStage>();
    s->min_contacts = static_cast<std::uint32_t>(cfg.integer("min_contacts", 3, 1, 100));
    ParameterReader read(cfg, remove_floaters_parameters, *s);
    read("max_passes");
    read("pass_cycles");
    // docs/model.md §5.1 step 5 counts contacts with U_n > 0 (tolerance 0); a tolerance also counts
    // near contacts, which a frictionless packing near jamming opens and closes all the time.
    read("gap_tolerance");
    s->eq = read_equilibrium(cfg, 200'000);
    return s;
  }
  if (type == "friction") {
    auto s = std::make_unique<FrictionStage>();
    s->friction = cfg.number("friction", std::nullopt, Range::non_negative());
    if (cfg.has("wall_friction")) s->wall_friction = cfg.number("wall_friction", std::nullopt, Range::non_negative());
    return s;
  }
  if (type == "bond_strength") {
    auto s = std::make_unique<BondStrengthStage>();
    s->factor = cfg.number("factor", 1.0, Range::positive());
    if (cfg.has("tensile_strength"))
      s->tensile = cfg.quantity("tensile_strength", Dimension::stress, std::nullopt, Range::non_negative());
    if (cfg.has("shear_strength"))
      s->shear = cfg.quantity("shear_strength", Dimension::stress, std::nullopt, Range::non_negative());
    if (cfg.has("failure")) s->failure = cfg.boolean("failure", true);
    return s;
  }
  if (type == "save") {
    auto s = std::make_unique<SaveStage>();
    s->file = cfg.output_name("file", "specimen.ckpt");
    if (s->file.empty()) cfg.fail("file", "must not be empty");
    return s;
  }
  return nullptr;
}

void describe_remove_floaters_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`remove_floaters`", remove_floaters_parameters);
}

}  // namespace dembreak
