#include "app/Scenario.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/HistoryWriter.h"
#include "app/Progress.h"
#include "app/Stages.h"
#include "core/Error.h"
#include "io/AtomicFile.h"

namespace dembreak {

namespace {

void parse_material(Config cfg, Simulation& sim, MaterialDefaults& defaults) {
  auto& law = sim.contact_law;
  defaults.density = cfg.quantity("density", Dimension::density, 2650.0, Range::positive());
  const std::string conv = cfg.choice("stiffness_convention", "pfc4", {"pfc4", "pfc5", "constant"});
  law.convention = conv == "pfc4"   ? StiffnessConvention::pfc4
                   : conv == "pfc5" ? StiffnessConvention::pfc5
                                    : StiffnessConvention::constant;
  if (law.convention == StiffnessConvention::constant) {
    law.kn = cfg.quantity("kn", Dimension::stiffness, std::nullopt, Range::positive());
    law.ks = cfg.quantity("ks", Dimension::stiffness, law.kn / 5.0, Range::non_negative());
    law.kn_over_ks = law.ks > 0.0 ? law.kn / law.ks : 0.0;
  } else {
    law.modulus = cfg.quantity("contact_modulus", Dimension::stress, std::nullopt, Range::positive());
    law.kn_over_ks = cfg.number("kn_over_ks", 5.0, Range::positive());
    const std::string wl = cfg.choice("wall_length", "R", {"R", "2R"});
    law.wall_length = wl == "R" ? WallLength::R : WallLength::twoR;
  }
  defaults.friction = cfg.number("friction", 0.0, Range::non_negative());
  const double wall_friction = cfg.number("wall_friction", 0.0, Range::non_negative());
  for (auto& w : sim.walls) w.friction = wall_friction;
  cfg.finish();
}

void write_crack_log(const std::filesystem::path& path, const Simulation& sim) {
  std::string out = "step,time,stage,mode,x,y,z,id_a,id_b,radius_multiplier,sigma_max,tau_max\n";
  for (const BondBreak& e : sim.bonds.breaks)
    out += fmt::format("{},{:.10e},{},{},{:.9e},{:.9e},{:.9e},{},{},{:.6f},{:.6e},{:.6e}\n", e.step, e.time,
                       sim.stage_names.at(e.stage), e.mode == BondState::broken_tension ? "tension" : "shear",
                       e.point.x, e.point.y, e.point.z, e.id_a, e.id_b, e.radius_multiplier, e.sigma_max, e.tau_max);
  write_file_atomically(path, out);
}

nlohmann::json bond_summary(const Simulation& sim) {
  const auto [tension, shear] = sim.bonds.broken_counts();
  nlohmann::json by_stage = nlohmann::json::object();
  for (const BondBreak& e : sim.bonds.breaks) {
    auto& entry = by_stage[sim.stage_names.at(e.stage)];
    if (entry.is_null()) entry = {{"tension", 0}, {"shear", 0}};
    auto& count = entry[e.mode == BondState::broken_tension ? "tension" : "shear"];
    count = count.get<std::size_t>() + 1;
  }
  const auto removed =
      static_cast<std::size_t>(std::count_if(sim.bonds.bonds.begin(), sim.bonds.bonds.end(),
                                             [](const ParallelBond& b) { return b.state == BondState::removed; }));
  return {{"installed", sim.bonds.bonds.size()},
          {"intact", sim.bonds.intact_count()},
          {"removed", removed},
          {"broken_tension", tension},
          {"broken_shear", shear},
          {"broken_by_stage", by_stage}};
}

}  // namespace

Scenario parse_scenario(toml::table table, const std::string& file_label) {
  Scenario sc;
  sc.table = std::move(table);
  auto file = std::make_shared<const std::string>(file_label);
  Config root(sc.table, "", file);
  Simulation& sim = sc.prototype;

  sc.seed = static_cast<std::uint64_t>(root.integer("seed", 1, 0));
  {
    Config d = root.table("domain");
    sim.domain.lo = d.vec3("lo", Dimension::length, Vec3{});
    sim.domain.hi = d.vec3("hi", Dimension::length, std::nullopt);
    for (int k = 0; k < 3; ++k)
      if (!(sim.domain.hi[k] > sim.domain.lo[k]))
        d.fail("hi", fmt::format("domain.hi on axis {} ({} m) must exceed domain.lo ({} m): the walls would overlap",
                                 "xyz"[k], sim.domain.hi[k], sim.domain.lo[k]));
    sim.domain.periodic = d.bool3("periodic", {false, false, false});
    sim.domain.initial_length = sim.domain.length();
    if (d.boolean("box_walls", true)) sim.add_box_walls();
    d.finish();
  }
  MaterialDefaults material;
  parse_material(root.table("material"), sim, material);
  {
    Config cfg = root.table("integration");
    auto& s = sim.integration;
    s.local_damping = cfg.number("local_damping", 0.7, {0.0, 1.0, false, true});
    s.safety_factor = cfg.number("safety_factor", 0.8, {0.0, 1.0, true, false});
    s.density_scale = cfg.number("density_scale", 1.0, Range::positive());
    s.gravity = cfg.vec3("gravity", Dimension::acceleration, Vec3{});
    s.timestep_interval = static_cast<int>(cfg.integer("timestep_interval", 100, 1, 1'000'000));
    // "auto" (the default) or a positive time.
    const toml::node* ts = sc.table["integration"]["timestep"].node();
    if (ts && !(ts->is_string() && *ts->value<std::string>() == "auto"))
      s.fixed_timestep = cfg.quantity("timestep", Dimension::time, std::nullopt, Range::positive());
    else
      cfg.string("timestep", "auto");
    cfg.finish();
  }
  {
    Config cfg = root.table("neighbor");
    sim.neighbor.skin = cfg.quantity("skin", Dimension::length, 0.0, Range::non_negative());
    sim.neighbor.sort_interval = static_cast<std::uint64_t>(cfg.integer("sort_interval", 2000, 0));
    cfg.finish();
  }
  {
    Config cfg = root.table("output");
    sc.history_interval = static_cast<std::uint64_t>(cfg.integer("history_interval", 100, 0));
    cfg.finish();
  }
  for (Config w : root.array_of_tables("walls")) {
    PlanarWall wall(w.string("name", std::nullopt), w.vec3("point", Dimension::length, std::nullopt),
                    w.vec3("normal", Dimension::dimensionless, std::nullopt));
    for (const auto& other : sim.walls)
      if (other.name == wall.name) w.fail("name", fmt::format("a wall named '{}' already exists", wall.name));
    wall.velocity = w.quantity("velocity", Dimension::velocity, 0.0);
    wall.friction = w.number("friction", 0.0, Range::non_negative());
    if (w.has("half_extent")) {
      const Vec3 e = w.vec3("half_extent", Dimension::length, std::nullopt);
      if (!(e.x > 0 && e.y > 0)) w.fail("half_extent", "the first two half-extents must be positive");
      wall.half_extent = std::array<double, 2>{e.x, e.y};
    }
    if (w.has("area")) wall.area = w.quantity("area", Dimension::dimensionless, std::nullopt, Range::positive());
    w.finish();
    sim.walls.push_back(std::move(wall));
  }
  auto stage_tables = root.array_of_tables("stages");
  if (stage_tables.empty()) root.fail("stages", "a scenario needs at least one [[stages]] table");
  for (std::size_t k = 0; k < stage_tables.size(); ++k)
    sc.stages.push_back(make_stage(stage_tables[k], sim, material, k));
  root.finish();
  return sc;
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  toml::table table;
  try {
    table = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw InputError(
        fmt::format("{}:{}:{}: malformed TOML: {}", file.string(), src.begin.line, src.begin.column, e.description()));
  }
  for (const auto& o : overrides) apply_override(table, o);
  return parse_scenario(std::move(table), file.string());
}

nlohmann::json run_scenario(Scenario& sc, const RunOptions& options) {
  std::filesystem::create_directories(options.out_dir);
  {
    std::ostringstream resolved;
    resolved << "# resolved scenario: every default filled in (defaults in SI units, given values as written)\n"
             << sc.table << '\n';
    write_file_atomically(options.out_dir / "scenario.resolved.toml", resolved.str());
  }
  Simulation& sim = sc.prototype;
  Random rng(sc.seed);
  HistoryWriter history(options.out_dir / "history.csv", sim);
  Progress progress(options.progress);
  nlohmann::json stages = nlohmann::json::array();
  for (std::size_t k = 0; k < sc.stages.size(); ++k) {
    Stage& stage = *sc.stages[k];
    sim.stage_names.push_back(stage.name);
    sim.stage_index = static_cast<std::uint32_t>(sim.stage_names.size() - 1);
    StageContext ctx{sim, rng, history, progress, stage.name, k, sc.stages.size(), sc.history_interval};
    const std::uint64_t step0 = sim.step;
    nlohmann::json report = stage.run(ctx);
    report["name"] = stage.name;
    report["type"] = stage.type();
    report["steps"] = sim.step - step0;
    stages.push_back(std::move(report));
  }
  history.commit();
  write_crack_log(options.out_dir / "cracks.csv", sim);

  nlohmann::json walls = nlohmann::json::object();
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    const auto& wall = sim.walls[w];
    walls[wall.name] = {{"stress_Pa", sim.wall_stress(w)},
                        {"force_N", {wall.force.x, wall.force.y, wall.force.z}},
                        {"position_m", {wall.point.x, wall.point.y, wall.point.z}},
                        {"contacts", wall.touching}};
  }
  nlohmann::json summary{
      {"dembreak_version", "0.1.0"},
      {"seed", sc.seed},
      {"particles", sim.particles.size()},
      {"contacts", sim.touching_contacts()},
      {"steps", sim.step},
      {"time_s", sim.time},
      {"timestep_s", sim.dt},
      {"critical_timestep_s", sim.particles.empty() ? 0.0 : sim.critical_time_step()},
      {"kinetic_energy_J", sim.kinetic_energy()},
      {"strain_energy_J", sim.strain_energy()},
      {"unbalanced_ratio", sim.unbalanced_force_ratio()},
      {"neighbor_rebuilds", sim.counters.rebuilds},
      {"spatial_sorts", sim.counters.sorts},
      {"walls", walls},
      {"bonds", bond_summary(sim)},
      {"stages", stages},
  };
  write_file_atomically(options.out_dir / "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace dembreak
