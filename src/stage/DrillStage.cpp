// The `drill` stage: a hole drilled by stiffness reduction and deletion of the grains inside it
// (docs/model.md §5.4).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "core/Error.h"
#include "drilling/Drilling.h"
#include "io/ParameterReader.h"
#include "measure/Measurement.h"
#include "stage/Progress.h"
#include "stage/StageParameters.h"
#include "stage/StageProgress.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

class DrillStage final : public Stage {
 public:
  double radius = 0.0;
  std::optional<VerticalAxis> axis;
  std::uint64_t steps = 10;                ///< N_d stiffness reductions, the last one deletes
  std::uint64_t cycles_per_step = 5000;    ///< cap of the cycling after each reduction
  double step_until_ratio = 0.01;          ///< … or until R_unb below this
  std::uint64_t final_cycles = 200'000;    ///< cap of the cycling after the deletion
  double final_until_ratio = 0.01;
  double min_rock_diameters = 3.0;
  /// R_unb of the balls within this distance of the axis (0: the whole specimen's, §5.5).
  double ratio_radius = 0.0;

  std::string type() const override { return "drill"; }
  std::optional<double> drilled_radius() const override { return radius; }
  void check_before_run(const Simulation& prototype, double largest_radius) const override {
    // The walls may still move (genesis, servo): the check at drilling time stays.
    check_rock_left(prototype, axis ? *axis : lateral_extent(prototype).centre(), 2.0 * largest_radius);
  }
  nlohmann::json run(StageContext& ctx) override {
    Simulation& sim = ctx.sim;
    // The axis is fixed when drilling begins (the servo walls move on while it is drilled), and
    // kept in checkpoints so that a resumed stage drills and measures about the same axis.
    DrillProgress drilling = ctx.stage_state.load<DrillProgress>();
    if (!drilling.axis_fixed) {
      const VerticalAxis c = axis ? *axis : lateral_extent(sim).centre();
      drilling.axis_x = c.x;
      drilling.axis_y = c.y;
      drilling.axis_fixed = true;
    }
    const VerticalAxis centre{drilling.axis_x, drilling.axis_y};
    if (ratio_radius > 0.0)
      ctx.unbalanced_ratio = [this, centre](const Simulation& s) { return s.unbalanced_force_ratio(near_axis(s, centre)); };
    auto& done = drilling.reductions_applied;
    auto& origin = drilling.cycling_began_at;
    if (!ctx.resumed && done == 0) {
      double d_max = 0.0;
      for (std::size_t i = 0; i < sim.particles.size(); ++i) d_max = std::max(d_max, 2.0 * sim.particles.radius[i]);
      check_rock_left(sim, centre, d_max);
    }
    bool resuming = ctx.resumed;
    auto& deleted = drilling.balls_deleted;
    ctx.progress.begin_stage(ctx.stage_name, 0);
    // A stage resumed in its final cycling (done == steps) continues that cycling.
    while (done < steps || resuming) {
      if (!resuming) {
        const std::uint64_t k = done + 1;
        if (k == steps) {
          deleted = delete_inside(sim, centre);
        } else {
          // s_k = 1 − k/N_d; every spring and stored incremental force with an inside ball is
          // multiplied by s_k / s_{k−1} (docs/model.md §5.4).
          const double s_prev = 1.0 - static_cast<double>(k - 1) / static_cast<double>(steps);
          const double s_now = 1.0 - static_cast<double>(k) / static_cast<double>(steps);
          soften_inside(sim, centre, s_now / s_prev);
        }
        done = k;
        origin = ctx.stage_cycles;
      }
      resuming = false;
      ctx.stage_state.store(drilling);
      const bool last = done == steps;
      const std::uint64_t cap = last ? final_cycles : cycles_per_step;
      run_cycles(ctx, origin + cap - std::min(origin + cap, ctx.stage_cycles),
                 last ? final_until_ratio : step_until_ratio);
    }
    ctx.progress.end_stage();
    const double ratio = ctx.unbalanced_ratio ? ctx.unbalanced_ratio(sim) : sim.unbalanced_force_ratio();
    ctx.unbalanced_ratio = nullptr;
    nlohmann::json report{{"hole_radius_m", radius},
            {"axis_m", {centre.x, centre.y}},
            {"particles_deleted", deleted},
            {"cycles", ctx.stage_cycles},
            {"unbalanced_ratio", ratio},
            {"reached_ratio", ratio < final_until_ratio}};
    if (ratio_radius > 0.0) {
      report["ratio_radius_m"] = ratio_radius;
      report["unbalanced_ratio_whole_specimen"] = sim.unbalanced_force_ratio();
    }
    return report;
  }

 private:
  /// Refuses a hole that leaves less than `min_rock_diameters` of the largest ball's diameter
  /// between the hole wall and a lateral wall: the measurement and breakout regions need rock.
  void check_rock_left(const Simulation& sim, const VerticalAxis& c, double d_max) const {
    for (const auto& w : sim.walls) {
      double to_wall = INFINITY;
      if (w.is_plane() && std::abs(w.normal.z) < 1.0 - 1e-12)
        to_wall = w.distance({c.x, c.y, w.point.z}) / std::hypot(w.normal.x, w.normal.y);
      else if (!w.is_plane() && w.inside && std::abs(w.normal.z) > 1.0 - 1e-12)
        to_wall = w.radius - std::hypot(c.x - w.point.x, c.y - w.point.y);
      if (!std::isfinite(to_wall)) continue;
      const double rock = to_wall - radius;
      if (rock < min_rock_diameters * d_max)
        throw InputError(fmt::format(
            "stage '{}': radius = {} m leaves {:.4g} m of rock to wall '{}', less than min_rock_diameters = {} "
            "diameters of the largest ball ({:.4g} m)",
            name, radius, rock, w.name, min_rock_diameters, min_rock_diameters * d_max));
    }
  }

  std::vector<std::uint8_t> near_axis(const Simulation& sim, const VerticalAxis& c) const {
    std::vector<std::uint8_t> near(sim.particles.size(), 0);
    for (std::size_t i = 0; i < near.size(); ++i) {
      const Vec3& x = sim.particles.position[i];
      near[i] = std::hypot(x.x - c.x, x.y - c.y) < ratio_radius ? 1 : 0;
    }
    return near;
  }

  void soften_inside(Simulation& sim, const VerticalAxis& c, double ratio) const {
    scale_grain_stiffness(sim.particles, sim.contacts, sim.bonds, sim.domain, sim.contact_law,
                          grains_in_hole(sim.particles, c, radius), ratio);
  }

  std::size_t delete_inside(Simulation& sim, const VerticalAxis& c) const {
    const std::vector<std::uint8_t> in = grains_in_hole(sim.particles, c, radius);
    const auto n = static_cast<std::size_t>(std::count(in.begin(), in.end(), std::uint8_t{1}));
    sim.remove_particles(in);  // their intact bonds become `removed`, not broken (§2.5)
    sim.update_time_step();
    return n;
  }
};

/// The drill stage's numeric parameters (docs/model.md §5.4), described once: the defaults are
/// DrillStage's initializers.
constexpr std::array<Parameter<DrillStage>, 8> drill_parameters{{
    {required(quantity_parameter("radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 1.0),
                                 "a: the hole's radius")),
     &DrillStage::radius},
    {count_parameter("steps", Range::closed(1.0, 1000.0), Range::closed(1.0, 100.0),
                     "N_d: N_d − 1 stiffness reductions s_k = 1 − k/N_d, then the inside balls are deleted"),
     &DrillStage::steps},
    {count_parameter("cycles_per_step", Range::closed(0.0, 1099511627776.0), Range::closed(0.0, 1e7),
                     "cap of the cycling after each reduction …"),
     &DrillStage::cycles_per_step},
    {number_parameter("step_until_ratio", Range::positive(), {0.0, 0.1, true, false}, "… or until R_unb below this"),
     &DrillStage::step_until_ratio},
    {count_parameter("final_cycles", Range::closed(0.0, 1099511627776.0), Range::closed(0.0, 1e8),
                     "cap of the cycling after the deletion …"),
     &DrillStage::final_cycles},
    {number_parameter("until_ratio", Range::positive(), {0.0, 0.1, true, false}, "… or until R_unb below this"),
     &DrillStage::final_until_ratio},
    {number_parameter("min_rock_diameters", Range::non_negative(), Range::closed(0.0, 100.0),
                      "a hole leaving less rock than this many largest-ball diameters to a lateral wall is refused"),
     &DrillStage::min_rock_diameters},
    {default_from(quantity_parameter("ratio_radius", Dimension::length, "mm", Range::positive(),
                                     Range::closed(1e-4, 1.0),
                                     "> `radius`: the ratio criteria take R_unb over the balls within this distance "
                                     "of the axis"),
                  "none: the whole specimen"),
     &DrillStage::ratio_radius},
}};

}  // namespace

std::unique_ptr<Stage> make_drill_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<DrillStage>();
  ParameterReader read(cfg, drill_parameters, *s);
  read("radius");
  s->axis = read_vertical_axis(cfg);
  read("steps");
  read("cycles_per_step");
  read("step_until_ratio");
  read("final_cycles");
  read("until_ratio");
  read("min_rock_diameters");
  if (cfg.has("ratio_radius")) {
    read("ratio_radius");
    if (!(s->ratio_radius > s->radius))
      cfg.fail("ratio_radius", fmt::format("{} m must exceed the hole radius {} m: the balls it selects are those left "
                                           "around the hole", s->ratio_radius, s->radius));
  }
  return s;
}

void describe_drill_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`drill`", drill_parameters);
}

}  // namespace dembreak
