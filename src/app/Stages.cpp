#include "app/Stages.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "app/HistoryWriter.h"
#include "app/Interrupt.h"
#include "app/Progress.h"
#include "app/StageProgress.h"
#include "core/Distribution.h"
#include "core/Error.h"
#include "io/ParameterReader.h"
#include "measure/InertialNumber.h"
#include "specimen/BondInstaller.h"
#include "specimen/RandomPacking.h"
#include "specimen/SpecimenParameters.h"

namespace dembreak {

namespace {

/// Stops the run (exit 3) when the state has become non-finite: a time step, stiffness, density
/// or load the arithmetic cannot hold makes positions, velocities or forces inf or NaN, and every
/// later output would be garbage.
void check_finite(const StageContext& ctx) {
  const Simulation& sim = ctx.sim;
  const ParticleStore& p = sim.particles;
  const auto finite = [](const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char* what = !finite(p.position[i])           ? "position"
                       : !finite(p.velocity[i])         ? "velocity"
                       : !finite(p.angular_velocity[i]) ? "angular velocity"
                       : !finite(p.force[i])            ? "force"
                                                        : nullptr;
    if (what)
      throw SimulationError(fmt::format(
          "stage '{}': step {}: ball {} has a non-finite {}: the state diverged. Check the time step, the "
          "stiffnesses, densities and radii, and the loads (gravity, servo targets)",
          ctx.stage_name, sim.step, p.id[i], what));
  }
  for (std::size_t w = 0; w < sim.walls.size(); ++w)
    if (!std::isfinite(sim.wall_stress(w)) || !std::isfinite(sim.walls[w].velocity))
      throw SimulationError(fmt::format("stage '{}': step {}: wall '{}' has a non-finite stress or velocity: the "
                                        "state diverged",
                                        ctx.stage_name, sim.step, sim.walls[w].name));
  if (!(sim.dt > 0.0 && std::isfinite(sim.dt)))
    throw SimulationError(fmt::format("stage '{}': step {}: the time step is {} s", ctx.stage_name, sim.step, sim.dt));
}

}  // namespace

std::uint64_t run_cycles(StageContext& ctx, std::uint64_t steps, double until_ratio) {
  const std::uint64_t history_interval = ctx.history_interval;
  Simulation& sim = ctx.sim;
  const std::uint64_t start = sim.step;
  double ratio = 0.0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    sim.cycle_once();
    ++ctx.stage_cycles;
    const bool record = history_interval > 0 && sim.step % history_interval == 0;
    // R_unb is checked every 100 cycles of the stage (docs/model.md §5.5), counted across resumes.
    const bool check = until_ratio > 0.0 && ctx.stage_cycles % ratio_check_interval == 0;
    if (ctx.stage_cycles % ratio_check_interval == 0) {
      check_finite(ctx);
      ctx.max_inertial_number = std::max(ctx.max_inertial_number, inertial_number(sim));
    }
    if (record || check || ctx.progress.enabled()) {
      if (record || check) ratio = ctx.unbalanced_ratio ? ctx.unbalanced_ratio(sim) : sim.unbalanced_force_ratio();
      if (record) ctx.history.record(sim, ctx.stage_name, ratio);
      ctx.progress.update(ctx.stage_cycles, sim.time, ratio);
    }
    // Before the checkpoint of the same step: a run resumed from it finds the frame written.
    if (ctx.vtk_interval > 0 && sim.step % ctx.vtk_interval == 0 && ctx.write_vtk_frame) ctx.write_vtk_frame(sim);
    if (check && ratio < until_ratio) break;
    if (const int sig = interrupt_requested()) {
      const std::filesystem::path file = ctx.out_dir / "interrupted.ckpt";
      ctx.save_checkpoint(file, nullptr);
      throw RunInterrupted{sig, file};
    }
    if (ctx.checkpoint_interval > 0 && sim.step % ctx.checkpoint_interval == 0)
      ctx.save_checkpoint(ctx.out_dir / (ctx.keep_checkpoints
                                             ? fmt::format("checkpoint-{:010d}-{}.ckpt", sim.step, ctx.stage_name)
                                             : std::string("checkpoint.ckpt")),
                          nullptr);
  }
  if (steps > 0) check_finite(ctx);
  return sim.step - start;
}

namespace {

class PackStage final : public Stage {
 public:
  PackSettings settings;
  std::string type() const override { return "pack"; }
  double largest_radius() const override {
    return settings.size_distribution ? settings.size_distribution->max_radius() : settings.radius_max;
  }
  nlohmann::json run(StageContext& ctx) override {
    // A signal during the insertion: the model is untouched and the generator is put back, so the
    // checkpoint resumes by repeating the insertion as begun (marked begun, so that the resume
    // keeps this stage's name once).
    PackProgress packing = ctx.stage_state.load<PackProgress>();
    const Random before = ctx.rng;
    std::size_t placed = 0;
    try {
      placed = pack_random(ctx.sim, settings, ctx.rng, [] { return interrupt_requested() != 0; });
    } catch (const PackingStopped&) {
      ctx.rng = before;
      packing.insertion_begun = true;
      ctx.stage_state.store(packing);
      const std::filesystem::path file = ctx.out_dir / "interrupted.ckpt";
      ctx.save_checkpoint(file, nullptr);
      throw RunInterrupted{interrupt_requested(), file};
    }
    ctx.sim.update_time_step();
    nlohmann::json report{{"placed", placed}};
    const SizeDistribution law = settings.size_distribution
                                     ? *settings.size_distribution
                                     : SizeDistribution::uniform(settings.radius_min, settings.radius_max);
    nlohmann::json psd{{"law", law.is_uniform() ? "uniform" : "table"},
                       {"mean_particle_volume_m3", law.mean_volume()},
                       {"equivalent_radius_m", std::cbrt(law.mean_volume() * 3.0 / (4.0 * std::numbers::pi))}};
    if (settings.count == 0)
      // The N of docs/model.md §5.1 step 2 in expectation, (1 − n_t) V / ⟨V⟩; `placed` fills the
      // solid volume exactly, so the two differ by the sampling scatter of Σ V_i.
      psd["expected_count"] = (1.0 - settings.target_porosity) * pack_region_volume(settings) / law.mean_volume();
    std::vector<double> diameters;
    for (const double r : law.radii()) diameters.push_back(2.0 * r);
    psd["basis"] = law.basis() == SizeDistribution::Basis::mass ? "mass" : "number";
    psd["interpolation"] = law.interpolation() == SizeDistribution::Interpolation::log ? "log" : "linear";
    psd["diameters_m"] = diameters;
    psd["passing"] = law.passing();
    report["size_distribution"] = psd;
    return report;
  }
};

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

class BondStage final : public Stage {
 public:
  BondSettings settings;
  std::string type() const override { return "bond"; }
  nlohmann::json run(StageContext& ctx) override {
    const BondInstallReport r = install_bonds(ctx.sim, settings, ctx.rng);
    ctx.sim.update_time_step();
    return {{"eligible_contacts", r.eligible}, {"bonds_installed", r.installed}};
  }
};

/// A value drawn per bond: a number or quantity (constant), or a table
/// {distribution = "constant"|"uniform"|"normal"|"weibull", value | min, max | mean, sd | mean, modulus}.
Distribution read_distribution(Config& cfg, std::string_view key, Dimension dim, std::optional<double> fallback,
                               Range range) {
  if (!cfg.is_table(key)) return Distribution::constant(cfg.quantity(key, dim, fallback, range));
  Config t = cfg.table(key);
  Distribution d;
  const std::string kind = t.choice("distribution", std::nullopt, {"constant", "uniform", "normal", "weibull"});
  if (kind == "constant") {
    d = Distribution::constant(t.quantity("value", dim, std::nullopt, range));
  } else if (kind == "uniform") {
    d.kind = Distribution::Kind::uniform;
    d.a = t.quantity("min", dim, std::nullopt, range);
    d.b = t.quantity("max", dim, std::nullopt, range);
    if (!(d.b > d.a)) t.fail("max", fmt::format("{} must exceed min = {}", d.b, d.a));
  } else if (kind == "normal") {
    d.kind = Distribution::Kind::normal;
    d.a = t.quantity("mean", dim, std::nullopt, range);
    d.b = t.quantity("sd", dim, std::nullopt, Range::non_negative());
  } else {
    d.kind = Distribution::Kind::weibull;
    d.a = t.quantity("mean", dim, std::nullopt, Range::positive());
    d.b = t.number("modulus", 3.0, Range::positive());
  }
  t.finish();
  return d;
}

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

std::unique_ptr<Stage> make_stage(Config& cfg, const Simulation& sim, const MaterialDefaults& material,
                                  std::size_t index, std::optional<double> drilled_radius) {
  const std::string type = cfg.choice("type", std::nullopt,
                                      {"pack", "expand", "bond", "cycle", "move_wall", "strain_cell", "servo",
                                       "remove_floaters", "friction", "save", "drill", "measure", "bond_strength", "figure", "breakout", "vtk", "forces",
                                       "crushing", "crushing_onset", "triaxial", "place", "prescribe"});
  std::unique_ptr<Stage> stage = make_genesis_stage(type, cfg, sim, material, index);
  if (!stage) stage = make_borehole_stage(type, cfg, sim);
  if (!stage) stage = make_breakout_stage(type, cfg, sim, drilled_radius);
  if (!stage) stage = make_vtk_stage(type, cfg, sim);
  if (!stage) stage = make_crushing_stage(type, cfg);
  if (!stage) stage = make_triaxial_stage(type, cfg, sim);
  constexpr std::int64_t max_steps = std::int64_t{1} << 40;
  if (stage) {
  } else if (type == "pack") {
    auto s = std::make_unique<PackStage>();
    auto& p = s->settings;
    ParameterReader read_pack(cfg, pack_parameters, p);
    p.lo = cfg.vec3("region_lo", Dimension::length, sim.domain.lo);
    p.hi = cfg.vec3("region_hi", Dimension::length, sim.domain.hi);
    for (int k = 0; k < 3; ++k)
      if (!(p.hi[k] > p.lo[k]))
        cfg.fail("region_hi", fmt::format("must exceed region_lo on axis {} ({} <= {})", "xyz"[k], p.hi[k], p.lo[k]));
    if (cfg.choice("region", "box", {"box", "cylinder"}) == "cylinder") {
      // The cylinder wall named by `cylinder` sets the axis and radius (vertical axes only).
      const std::string name = cfg.string("cylinder", std::nullopt);
      std::size_t w = 0;
      try {
        w = sim.wall_index(name);
      } catch (const InputError& e) {
        cfg.fail("cylinder", e.what());
      }
      const Wall& c = sim.walls[w];
      if (c.is_plane() || !c.inside || std::abs(std::abs(c.normal.z) - 1.0) > 1e-12)
        cfg.fail("cylinder", fmt::format("wall '{}' must be a cylinder about a vertical axis with the specimen inside",
                                         name));
      p.cylinder = true;
      p.axis_x = c.point.x;
      p.axis_y = c.point.y;
      p.cylinder_radius = c.radius;
    }
    if (cfg.has("size_distribution") && !cfg.is_table("size_distribution"))
      cfg.fail("size_distribution", "expected a table: { diameters = [...], passing = [...], basis = \"mass\" } or "
                                    "{ file = \"psd.csv\" }");
    if (cfg.is_table("size_distribution")) {
      // A cumulative curve (docs/model.md §10.3 `psd`): inline (`diameters`, `passing`) or from a
      // CSV file (path relative to the working directory).
      Config t = cfg.table("size_distribution");
      (void)t.choice("type", "table", {"table"});
      const auto basis = t.choice("basis", "mass", {"mass", "number"}) == "mass" ? SizeDistribution::Basis::mass
                                                                                : SizeDistribution::Basis::number;
      const auto interpolation = t.choice("interpolation", "linear", {"linear", "log"}) == "log"
                                     ? SizeDistribution::Interpolation::log
                                     : SizeDistribution::Interpolation::linear;
      if (t.has("file")) {
        if (t.has("diameters") || t.has("passing"))
          t.fail("file", "give either a file or the diameters and passing arrays, not both");
        const std::string file = t.input_path("file", std::nullopt);
        t.finish();
        try {
          p.size_distribution = SizeDistribution::from_csv(file, basis, interpolation);
        } catch (const InputError& e) {
          cfg.fail("size_distribution", e.what());
        }
      } else {
        const std::vector<double> diameters = t.quantity_list("diameters", Dimension::length);
        const std::vector<double> passing = t.quantity_list("passing", Dimension::dimensionless);
        t.finish();
        if (const auto fault = SizeDistribution::check_table(diameters, passing)) t.fail(fault->key, fault->message);
        std::vector<double> radii;
        for (const double d : diameters) radii.push_back(0.5 * d);
        p.size_distribution = SizeDistribution::table(std::move(radii), passing, basis, interpolation);
      }
      p.radius_min = p.size_distribution->min_radius();
      p.radius_max = p.size_distribution->max_radius();
      if (cfg.has("radius_min") || cfg.has("radius_max"))
        cfg.fail(cfg.has("radius_min") ? "radius_min" : "radius_max",
                 "the size_distribution table sets the sizes; drop radius_min and radius_max");
    } else {
      read_pack("radius_min");
      read_pack("radius_max");
      if (p.radius_max < p.radius_min)
        cfg.fail("radius_max", fmt::format("{} m is below radius_min = {} m", p.radius_max, p.radius_min));
    }
    read_pack("radius_scale");
    read_pack("count");
    read_pack("target_porosity", p.count ? 0.0 : 0.4);
    if (p.count == 0 && p.target_porosity < 0.26)
      cfg.fail("target_porosity", fmt::format("{} is below the densest sphere packing (0.26); no packing can reach it",
                                              p.target_porosity));
    // The ball count is bounded before anything is allocated: (1 − n_t) V / ⟨V⟩ balls (§5.1 step 2)
    // at about 1.5 kB each (the full-scale far field's resident memory per ball).
    const auto max_particles = static_cast<std::uint64_t>(cfg.integer("max_particles", 10'000'000, 1));
    {
      const double mean_volume = p.size_distribution
                                     ? p.size_distribution->mean_volume()
                                     : SizeDistribution::uniform(p.radius_min, p.radius_max).mean_volume();
      const double expected = p.count ? static_cast<double>(p.count)
                                      : (1.0 - p.target_porosity) * pack_region_volume(p) / mean_volume;
      if (!(expected <= static_cast<double>(max_particles)))
        cfg.fail(p.count ? "count" : "target_porosity",
                 fmt::format("this pack would create about {:.3g} balls (about {:.3g} GiB), above max_particles = {}; "
                             "check the region and the radii, or raise max_particles",
                             expected, expected * 1.5e3 / 1073741824.0, max_particles));
    }
    read_pack("density", material.density);
    read_pack("friction", material.friction);
    read_pack("max_attempts");
    stage = std::move(s);
  } else if (type == "expand") {
    auto s = std::make_unique<ExpandStage>();
    ParameterReader read(cfg, expand_parameters, *s);
    read("factor");
    read("cycles");
    read("increments", static_cast<double>(s->cycles));
    read("settle_cycles");
    stage = std::move(s);
  } else if (type == "bond") {
    auto s = std::make_unique<BondStage>();
    auto& b = s->settings;
    ParameterReader read(cfg, bond_parameters, b);
    read("fraction");
    read("gap_tolerance");
    read("cement_modulus");
    read("pb_kn_over_ks");
    read("moment_factor");
    read("friction_angle");
    b.tensile_strength =
        read_distribution(cfg, "tensile_strength", Dimension::stress, std::nullopt, Range::non_negative());
    b.cohesion = read_distribution(cfg, "shear_strength", Dimension::stress, std::nullopt, Range::non_negative());
    if (cfg.is_table("radius_multiplier")) {
      b.radius_multiplier =
          read_distribution(cfg, "radius_multiplier", Dimension::dimensionless, std::nullopt, {0.0, 1.0, false, false});
      const auto& m = b.radius_multiplier;
      const bool ok = m.kind == Distribution::Kind::uniform    ? (m.a >= 0.0 && m.b <= 1.0)
                      : m.kind == Distribution::Kind::constant ? (m.a > 0.0 && m.a <= 1.0)
                                                               : false;
      if (!ok)
        cfg.fail("radius_multiplier",
                 "must be a constant in (0, 1] or {distribution = \"uniform\", min, max} with 0 <= min < max <= 1");
    } else if (cfg.has("radius_multiplier")) {
      b.radius_multiplier =
          Distribution::constant(cfg.number("radius_multiplier", std::nullopt, {0.0, 1.0, true, false}));
    } else {
      // Default [Paper]: λ̄ uniform on (0, 1] (docs/model.md §2.1).
      cfg.insert_default("radius_multiplier", toml::table{{"distribution", "uniform"}, {"min", 0.0}, {"max", 1.0}});
      b.radius_multiplier = Distribution{Distribution::Kind::uniform, 0.0, 1.0};
    }
    stage = std::move(s);
  } else if (type == "cycle") {
    auto s = std::make_unique<CycleStage>();
    s->steps = static_cast<std::uint64_t>(cfg.integer("steps", std::nullopt, 0, max_steps));
    s->until_ratio = cfg.number("until_ratio", 0.0, Range::non_negative());
    stage = std::move(s);
  } else if (type == "move_wall") {
    auto s = std::make_unique<MoveWallStage>();
    s->wall = cfg.string("wall", std::nullopt);
    try {
      (void)sim.wall_index(s->wall);
    } catch (const InputError& e) {
      cfg.fail("wall", e.what());
    }
    s->velocity = cfg.quantity("velocity", Dimension::velocity, std::nullopt);
    s->steps = static_cast<std::uint64_t>(cfg.integer("steps", std::nullopt, 0, max_steps));
    stage = std::move(s);
  } else {
    auto s = std::make_unique<StrainCellStage>();
    s->compression_rate = cfg.vec3("compression_rate", Dimension::rate, std::nullopt);
    for (int k = 0; k < 3; ++k)
      if (s->compression_rate[k] != 0.0 && !sim.domain.periodic[k])
        cfg.fail("compression_rate", fmt::format("axis {} is not periodic (domain.periodic)", "xyz"[k]));
    s->steps = static_cast<std::uint64_t>(cfg.integer("steps", std::nullopt, 0, max_steps));
    stage = std::move(s);
  }
  stage->name = cfg.string("name", fmt::format("{}-{}", type, index));
  // Names address stages in --set (stages.NAME.key; a name of digits only would read as an index)
  // and name kept checkpoint files.
  if (stage->name.empty() || stage->name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                           "0123456789_-") != std::string::npos ||
      std::all_of(stage->name.begin(), stage->name.end(), [](char c) { return c >= '0' && c <= '9'; }))
    cfg.fail("name", fmt::format("'{}': a stage name is letters, digits, '_' and '-', not only digits", stage->name));
  cfg.finish();
  return stage;
}

void describe_expand_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`expand`", expand_parameters);
}

}  // namespace dembreak
