// The scenario parser (app/Scenario.h): the global tables ([domain], [material], [[walls]],
// [integration], [neighbor], [crushing], [output]) and each [[stages]] table through the stage
// registry (stage/StageRegistry.h), every key checked before anything runs.
#include "app/Scenario.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/MaterialParameters.h"
#include "app/ScenarioParameters.h"
#include "checkpoint/Checkpoint.h"
#include "core/Error.h"
#include "crushing/CrushingParameters.h"
#include "engine/EngineParameters.h"
#include "io/ParameterReader.h"
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

void parse_material(Config cfg, Simulation& sim, MaterialDefaults& defaults) {
  auto& law = sim.contact_law;
  MaterialSettings m;
  ParameterReader read(cfg, material_parameters, m);
  defaults.density = read("density");
  const std::string model = cfg.choice("contact_law", "linear", {"linear", "hertz_mindlin"});
  if (model == "hertz_mindlin") {
    // docs/model.md §1.4: the grains' G and ν; ν = 0.5 would make K_n infinite.
    law.model = ContactModel::hertz_mindlin;
    law.hertz.shear_modulus = read("shear_modulus");
    law.hertz.poisson_ratio = read("poisson_ratio");
    law.hertz.timestep_overlap = read("timestep_overlap");
  } else {
    auto& linear = law.linear;
    const std::string conv = cfg.choice("stiffness_convention", "pfc4", {"pfc4", "pfc5", "constant"});
    linear.convention = conv == "pfc4"   ? StiffnessConvention::pfc4
                        : conv == "pfc5" ? StiffnessConvention::pfc5
                                         : StiffnessConvention::constant;
    if (linear.convention == StiffnessConvention::constant) {
      linear.kn = read("kn");
      linear.ks = read("ks", linear.kn / 5.0);
      linear.kn_over_ks = linear.ks > 0.0 ? linear.kn / linear.ks : 0.0;
    } else {
      linear.modulus = read("contact_modulus");
      linear.kn_over_ks = read("kn_over_ks");
      const std::string wl = cfg.choice("wall_length", "R", {"R", "2R"});
      linear.wall_length = wl == "R" ? WallLength::R : WallLength::twoR;
    }
  }
  defaults.friction = read("friction");
  const double wall_friction = read("wall_friction");
  for (auto& w : sim.walls) w.friction = wall_friction;
  cfg.finish();
}

/// The [crushing] table (docs/model.md §6); every key has a default.
void parse_crushing(Config cfg, CrushingSettings& s) {
  ParameterReader read(cfg, crushing_parameters, s);
  s.enabled = cfg.boolean("enabled", false);
  const std::string dist = cfg.choice("strength_distribution", "weibull", {"weibull", "constant", "normal"});
  s.distribution = dist == "weibull"    ? CrushStrengthDistribution::weibull
                   : dist == "constant" ? CrushStrengthDistribution::constant
                                        : CrushStrengthDistribution::normal;
  read("mean_strength");
  read("weibull_modulus");
  read("strength_sd");
  read("strength_min");
  if (s.distribution == CrushStrengthDistribution::normal && !(s.strength_min < s.mean_strength))
    cfg.fail("strength_min", fmt::format("{} Pa must lie below mean_strength = {} Pa (the normal distribution is "
                                         "truncated there)",
                                         s.strength_min, s.mean_strength));
  s.size_effect = cfg.boolean("size_effect", false);
  if (s.size_effect && s.distribution != CrushStrengthDistribution::weibull)
    cfg.fail("size_effect", fmt::format("applies to strength_distribution = \"weibull\" only, not \"{}\"", dist));
  read("reference_diameter");
  s.force = cfg.choice("crush_force", "total", {"total", "linear_only"}) == "total" ? CrushForce::total
                                                                                  : CrushForce::linear_only;
  read("crushed_stiffness_factor");
  read("crushed_radius_factor");
  const std::string recovery = cfg.choice("recovery", "relative", {"relative", "absolute", "none"});
  s.recovery = recovery == "relative"   ? CrushRecovery::relative
               : recovery == "absolute" ? CrushRecovery::absolute
                                        : CrushRecovery::none;
  read("recovery_porosity_drop");
  read("recovery_porosity_initial");
  read("recovery_porosity_min");
  if (s.recovery == CrushRecovery::absolute && !(s.recovery_porosity_min < s.recovery_porosity_initial))
    cfg.fail("recovery_porosity_min", fmt::format("{} must lie below recovery_porosity_initial = {}",
                                                  s.recovery_porosity_min, s.recovery_porosity_initial));
  read("local_porosity_radius");
  read("lattice_spacing");
  if (!(s.lattice_spacing < s.local_porosity_radius))
    cfg.fail("lattice_spacing", fmt::format("{} m must be below local_porosity_radius = {} m", s.lattice_spacing,
                                            s.local_porosity_radius));
  // Each crushed grain's disc is sampled on (2 R / δ)² lattice columns (§6.4): bounded so that a
  // mistyped spacing stops here rather than in an allocation of the recovery pass.
  if (s.local_porosity_radius / s.lattice_spacing > 1000.0)
    cfg.fail("lattice_spacing", fmt::format("{} m would sample each local-porosity disc on about {:.3g} columns; "
                                            "it must be at least local_porosity_radius / 1000 = {} m",
                                            s.lattice_spacing,
                                            std::pow(2.0 * s.local_porosity_radius / s.lattice_spacing, 2),
                                            s.local_porosity_radius / 1000.0));
  read("check_interval");
  s.scales_bonds = cfg.boolean("crush_scales_bonds", false);
  s.breaks_bonds = cfg.boolean("crush_breaks_bonds", false);
  cfg.finish();
}

/// Refuses facing planes that have crossed (the specimen side of one lies behind the other).
void check_walls_apart(Config& root, const Simulation& sim) {
  for (std::size_t i = 0; i < sim.walls.size(); ++i)
    for (std::size_t j = i + 1; j < sim.walls.size(); ++j) {
      const Wall &a = sim.walls[i], &b = sim.walls[j];
      if (!a.is_plane() || !b.is_plane() || dot(a.normal, b.normal) > -1.0 + 1e-9) continue;
      const double gap = dot(b.point - a.point, a.normal);
      if (gap <= 0.0)
        root.fail("walls", fmt::format("walls '{}' and '{}' face each other {:.6g} m apart the wrong way: they "
                                       "overlap; move their points so the specimen lies between them",
                                       a.name, b.name, gap));
    }
}

void parse_walls(Config& root, Simulation& sim) {
  for (Config w : root.array_of_tables("walls")) {
    const std::string name = w.string("name", std::nullopt);
    for (const auto& other : sim.walls)
      if (other.name == name) w.fail("name", fmt::format("a wall named '{}' already exists", name));
    const std::string shape = w.choice("type", "plane", {"plane", "cylinder"});
    Wall wall;
    ParameterReader read(w, wall_parameters, wall);
    if (shape == "plane") {
      const Vec3 point = read.vector("point", std::nullopt);
      const Vec3 normal = read.vector("normal", std::nullopt);
      wall = Wall(name, point, normal);
      if (w.has("half_extent")) {
        const Vec3 e = read_vector_parameter(w, wall_optional_parameters[0], std::nullopt);
        if (!(e.x > 0 && e.y > 0)) w.fail("half_extent", "the first two half-extents must be positive");
        wall.half_extent = std::array<double, 2>{e.x, e.y};
      }
    } else {
      const Vec3 point = read.vector("point");
      const Vec3 axis = read.vector("axis");
      if (!(norm(axis) > 0.0)) w.fail("axis", "must be a non-zero vector");
      wall = Wall::cylinder(name, point, axis, read("radius"), w.boolean("inside", true));
      if (const auto half_length = read_parameter_if_given(w, wall_optional_parameters[1]))
        wall.half_extent = std::array<double, 2>{*half_length, 0.0};
    }
    read("velocity");
    read("friction");
    wall.area = read_parameter_if_given(w, wall_optional_parameters[2]);
    w.finish();
    sim.walls.push_back(std::move(wall));
  }
  check_walls_apart(root, sim);
}

}  // namespace

Scenario parse_scenario(toml::table table, const std::string& file_label) {
  Scenario sc;
  sc.table = std::move(table);
  auto file = std::make_shared<const std::string>(file_label);
  Config root(sc.table, "", file);
  Simulation& sim = sc.prototype;

  ParameterReader(root, seed_parameters, sc)("seed");
  MaterialDefaults material{MaterialSettings{}.density, MaterialSettings{}.friction};
  if (root.has("specimen")) {
    // The model comes from a checkpoint: its particles, contacts, bonds, walls, material and
    // settings; [integration] and [neighbor] may still override settings.
    sc.specimen = root.input_path("specimen", std::nullopt);
    for (const char* key : {"domain", "material", "walls"})
      if (root.has(key))
        root.fail(key, fmt::format("comes from the specimen '{}'; remove [{}] or drop `specimen`", sc.specimen, key));
    RunPosition ignored;
    try {
      read_checkpoint(sc.specimen, sim, ignored);
    } catch (const InputError& e) {
      root.fail("specimen", e.what());
    }
  } else {
    Config d = root.table("domain");
    ParameterReader read(d, domain_parameters, sim.domain);
    read.vector("lo");
    read.vector("hi");
    for (int k = 0; k < 3; ++k)
      if (!(sim.domain.hi[k] > sim.domain.lo[k]))
        d.fail("hi", fmt::format("domain.hi on axis {} ({} m) must exceed domain.lo ({} m): the walls would overlap",
                                 "xyz"[k], sim.domain.hi[k], sim.domain.lo[k]));
    sim.domain.periodic = d.bool3("periodic", {false, false, false});
    sim.domain.initial_length = sim.domain.length();
    if (d.boolean("box_walls", true)) sim.add_box_walls();
    d.finish();
    parse_material(root.table("material"), sim, material);
    parse_walls(root, sim);
  }
  const bool from_specimen = !sc.specimen.empty();
  if (!from_specimen || root.has("integration")) {
    // With a specimen, a given [integration] replaces its settings (absent keys take defaults).
    Config cfg = root.table("integration");
    auto& s = sim.integration;
    const double density_scale_before = s.density_scale;
    ParameterReader read(cfg, integration_parameters, s);
    read("local_damping");
    read("safety_factor");
    read("density_scale");
    ParameterReader(cfg, gravity_parameters, s).vector("gravity");
    read("timestep_interval");
    // "auto" (the default) or a positive time.
    const toml::node* ts = sc.table["integration"]["timestep"].node();
    if (ts && !(ts->is_string() && *ts->value<std::string>() == "auto"))
      s.fixed_timestep = read_parameter(cfg, timestep_parameter, std::nullopt);
    else {
      cfg.string("timestep", "auto");
      s.fixed_timestep = 0.0;
    }
    cfg.finish();
    if (from_specimen && s.density_scale != density_scale_before) sim.set_density_scale(s.density_scale);
  }
  if (!from_specimen || root.has("neighbor")) {
    Config cfg = root.table("neighbor");
    ParameterReader read(cfg, neighbor_parameters, sim.neighbor);
    read("skin");
    read("sort_interval");
    cfg.finish();
  }
  if (!from_specimen || root.has("crushing")) parse_crushing(root.table("crushing"), sim.crushing.settings);
  sim.crushing.settings.seed = sc.seed;
  {
    Config cfg = root.table("output");
    ParameterReader read(cfg, output_parameters, sc);
    read("history_interval");
    read("checkpoint_interval");
    sc.keep_checkpoints = cfg.boolean("keep_checkpoints", false);
    read("vtk_interval");
    VtkOutput& frames = sc.vtk_frames;
    frames.directory = cfg.output_name("vtk_directory", "vtk");
    frames.collection = cfg.output_name("vtk_collection", "series.pvd");
    if (std::filesystem::path(frames.collection).extension() != ".pvd")
      cfg.fail("vtk_collection", fmt::format("'{}' must end in .pvd", frames.collection));
    frames.encoding = read_vtk_encoding(cfg, "vtk_format", "vtk_compress");
    frames.contacts = cfg.boolean("vtk_contacts", true);
    cfg.finish();
  }
  auto stage_tables = root.array_of_tables("stages");
  if (stage_tables.empty()) root.fail("stages", "a scenario needs at least one [[stages]] table");
  std::optional<double> drilled_radius;
  std::vector<std::string> stage_addresses;  // stages.NAME for a named stage, else stages.INDEX
  for (std::size_t k = 0; k < stage_tables.size(); ++k) {
    sc.stages.push_back(make_stage(stage_tables[k], {sim, material, k, drilled_radius}));
    if (const auto r = sc.stages.back()->drilled_radius()) drilled_radius = r;
    for (std::size_t j = 0; j < k; ++j)
      if (sc.stages[j]->name == sc.stages[k]->name)
        throw InputError(fmt::format("{}: stages.{}.name: '{}' is already the name of stages.{}; stage names must be "
                                     "unique",
                                     file_label, k, sc.stages[k]->name, j));
    stage_addresses.push_back(stage_tables[k].address());
  }
  root.finish();
  sc.input_warnings = root.warnings();
  double largest = 0.0;
  for (const double r : sim.particles.radius) largest = std::max(largest, r);
  for (const auto& stage : sc.stages) largest = std::max(largest, stage->largest_radius());
  for (std::size_t k = 0; k < sc.stages.size(); ++k) {
    try {
      sc.stages[k]->check_before_run(sim, largest);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}: {}", file_label, stage_addresses[k], e.what()));
    }
  }
  return sc;
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  toml::table table = parse_toml_file(file);
  for (const auto& o : overrides) apply_override(table, o);
  return parse_scenario(std::move(table), file.string());
}

void print_input_warnings(const Scenario& sc) {
  for (const std::string& w : sc.input_warnings) std::fprintf(stderr, "dembreak: warning: %s\n", w.c_str());
}

}  // namespace dembreak
