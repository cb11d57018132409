#include "app/Scenario.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include "app/HistoryWriter.h"
#include "app/Interrupt.h"
#include "app/MaterialParameters.h"
#include "app/Progress.h"
#include "app/Provenance.h"
#include "Version.h"
#include "app/Stages.h"
#include "checkpoint/Checkpoint.h"
#include "core/Error.h"
#include "engine/EngineParameters.h"
#include "io/AtomicFile.h"
#include "io/ParameterReader.h"
#include "measure/InertialNumber.h"
#include "specimen/SizeDistribution.h"
#include "specimen/SpecimenMetrics.h"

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

void write_crack_log(const std::filesystem::path& path, const Simulation& sim) {
  std::string out = "step,time_s,stage,mode,x_m,y_m,z_m,id_a,id_b,radius_multiplier,sigma_max_Pa,tau_max_Pa\n";
  for (const BondBreak& e : sim.bonds.breaks)
    // The cycle of the failure as history.csv counts it, at the time its cycle began; λ̄ and the
    // stresses at the failure in full double precision (they are compared with σ̄_c, c̄).
    out += fmt::format("{},{:.10e},{},{},{:.9e},{:.9e},{:.9e},{},{},{:.17g},{:.17g},{:.17g}\n", reported_step(e.step), e.time,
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
      static_cast<std::size_t>(std::count(sim.bonds.state.begin(), sim.bonds.state.end(), BondState::removed));
  return {{"installed", sim.bonds.size()},
          {"intact", sim.bonds.intact_count()},
          {"removed", removed},
          {"broken_tension", tension},
          {"broken_shear", shear},
          {"broken_by_stage", by_stage}};
}

/// The balls held at a prescribed velocity and spin (a `prescribe` stage) and what holds them
/// there: the resultant force and moment of their contacts, bonds and gravity in the last cycle
/// (docs/model.md §0.3: a bond's moment and the lever arm of its force), which the prescribed
/// motion balances. Listed by id, the first 100; their total force always.
nlohmann::json prescribed_summary(const Simulation& sim) {
  const ParticleStore& p = sim.particles;
  std::vector<std::pair<std::uint64_t, std::size_t>> held;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (has_flag(p.flags[i], ParticleFlag::fixed_velocity)) held.emplace_back(p.id[i], i);
  std::sort(held.begin(), held.end());
  const auto triple = [](const Vec3& v) { return nlohmann::json{v.x, v.y, v.z}; };
  Vec3 total{};
  nlohmann::json balls = nlohmann::json::array();
  for (const auto& [id, i] : held) {
    total += p.force[i];
    if (balls.size() < 100)
      balls.push_back({{"id", id},
                       {"position_m", triple(p.position[i])},
                       {"velocity_m_per_s", triple(p.velocity[i])},
                       {"spin_rad_per_s", triple(p.angular_velocity[i])},
                       {"force_N", triple(p.force[i])},
                       {"torque_Nm", triple(p.torque[i])}});
  }
  return {{"count", held.size()}, {"force_N", triple(total)}, {"balls", balls}};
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
    if (shape == "plane") {
      wall = Wall(name, w.vec3("point", Dimension::length, std::nullopt),
                  w.vec3("normal", Dimension::dimensionless, std::nullopt));
      if (w.has("half_extent")) {
        const Vec3 e = w.vec3("half_extent", Dimension::length, std::nullopt);
        if (!(e.x > 0 && e.y > 0)) w.fail("half_extent", "the first two half-extents must be positive");
        wall.half_extent = std::array<double, 2>{e.x, e.y};
      }
    } else {
      const Vec3 axis = w.vec3("axis", Dimension::dimensionless, Vec3{0, 0, 1});
      if (!(norm(axis) > 0.0)) w.fail("axis", "must be a non-zero vector");
      wall = Wall::cylinder(name, w.vec3("point", Dimension::length, Vec3{}), axis,
                            w.quantity("radius", Dimension::length, std::nullopt, Range::positive()),
                            w.boolean("inside", true));
      if (w.has("half_length"))
        wall.half_extent =
            std::array<double, 2>{w.quantity("half_length", Dimension::length, std::nullopt, Range::positive()), 0.0};
    }
    wall.velocity = w.quantity("velocity", Dimension::velocity, 0.0);
    wall.friction = w.number("friction", 0.0, Range::non_negative());
    if (w.has("area")) wall.area = w.quantity("area", Dimension::dimensionless, std::nullopt, Range::positive());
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

  sc.seed = static_cast<std::uint64_t>(root.integer("seed", 1, 0));
  MaterialDefaults material;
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
    s.gravity = cfg.vec3("gravity", Dimension::acceleration, Vec3{});
    read("timestep_interval");
    // "auto" (the default) or a positive time.
    const toml::node* ts = sc.table["integration"]["timestep"].node();
    if (ts && !(ts->is_string() && *ts->value<std::string>() == "auto"))
      s.fixed_timestep = cfg.quantity("timestep", Dimension::time, std::nullopt, Range::positive());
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
    sc.history_interval = static_cast<std::uint64_t>(cfg.integer("history_interval", 100, 0));
    sc.checkpoint_interval = static_cast<std::uint64_t>(cfg.integer("checkpoint_interval", 0, 0));
    sc.keep_checkpoints = cfg.boolean("keep_checkpoints", false);
    sc.vtk_interval = static_cast<std::uint64_t>(cfg.integer("vtk_interval", 0, 0));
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
  for (std::size_t k = 0; k < stage_tables.size(); ++k) {
    sc.stages.push_back(make_stage(stage_tables[k], sim, material, k, drilled_radius));
    if (const auto r = sc.stages.back()->drilled_radius()) drilled_radius = r;
    for (std::size_t j = 0; j < k; ++j)
      if (sc.stages[j]->name == sc.stages[k]->name)
        throw InputError(fmt::format("{}: stages.{}.name: '{}' is already the name of stages.{}; stage names must be "
                                     "unique",
                                     file_label, k, sc.stages[k]->name, j));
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
      throw InputError(fmt::format("{}: stages.{}: {}", file_label, k, e.what()));
    }
  }
  return sc;
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  toml::table table = parse_toml_file(file);
  for (const auto& o : overrides) apply_override(table, o);
  return parse_scenario(std::move(table), file.string());
}

namespace {

std::string stage_signature(const Scenario& sc) {
  std::string sig;
  for (const auto& st : sc.stages) sig += st->type() + ":" + st->name + ";";
  return sig;
}

/// The grain-size law of the last `pack` stage, uniform or a table: the target the specimen's
/// curve is compared with (the stage report holds the law, so a resumed run finds it too).
std::optional<SizeDistribution> target_size_distribution(const nlohmann::json& stages) {
  std::optional<SizeDistribution> target;
  for (const auto& st : stages) {
    if (st.value("type", "") != "pack" || !st.contains("size_distribution")) continue;
    const auto& psd = st["size_distribution"];
    std::vector<double> radii;
    for (const double d : psd["diameters_m"].get<std::vector<double>>()) radii.push_back(0.5 * d);
    if (psd["law"] == "uniform") {
      target = SizeDistribution::uniform(radii.front(), radii.back());
      continue;
    }
    target = SizeDistribution::table(
        std::move(radii), psd["passing"].get<std::vector<double>>(),
        psd["basis"] == "mass" ? SizeDistribution::Basis::mass : SizeDistribution::Basis::number,
        psd["interpolation"] == "log" ? SizeDistribution::Interpolation::log : SizeDistribution::Interpolation::linear);
  }
  return target;
}

/// `count` diameters evenly spaced in log D from lo to hi (a grading curve's axis).
std::vector<double> log_spaced(double lo, double hi, int count) {
  std::vector<double> d;
  for (int k = 0; k < count; ++k)
    d.push_back(k == count - 1 ? hi : lo * std::pow(hi / lo, static_cast<double>(k) / (count - 1)));
  return d;
}

/// Grain-size curve of the specimen (the study's Fig. 2) for summary.json: at the target's
/// diameters when the pack stage took a table, otherwise at 21 diameters log-spaced over the
/// specimen's range; with the pack stage's law there and the largest differences from it.
nlohmann::json size_distribution_summary(const Simulation& sim, const nlohmann::json& stages) {
  const auto& p = sim.particles;
  if (p.empty()) return nullptr;
  const auto [r_min, r_max] = std::minmax_element(p.radius.begin(), p.radius.end());
  const auto target = target_size_distribution(stages);
  std::vector<double> diameters;
  if (target && !target->is_uniform())
    for (const double r : target->radii()) diameters.push_back(2.0 * r);
  else
    diameters = log_spaced(2.0 * *r_min, 2.0 * *r_max, 21);
  const SizeCurve c = size_curve(p.radius, p.density, diameters);
  double volume = 0.0;
  for (const double r : p.radius) volume += (4.0 / 3.0) * std::numbers::pi * r * r * r;
  volume /= static_cast<double>(p.size());
  nlohmann::json j{{"diameters_m", c.diameters},
                   {"passing_by_mass", c.by_mass},
                   {"passing_by_number", c.by_number},
                   {"diameter_min_m", 2.0 * *r_min},
                   {"diameter_max_m", 2.0 * *r_max},
                   {"mean_particle_volume_m3", volume},
                   {"equivalent_radius_m", std::cbrt(volume * 3.0 / (4.0 * std::numbers::pi))}};
  if (target) {
    std::vector<double> by_mass, by_number;
    for (const double d : diameters) {
      by_mass.push_back(target->passing_by_mass(0.5 * d));
      by_number.push_back(target->passing_by_number(0.5 * d));
    }
    j["target"] = {
        {"law", target->is_uniform() ? "uniform" : "table"},
        {"basis", target->basis() == SizeDistribution::Basis::mass ? "mass" : "number"},
        {"passing_by_mass", by_mass},
        {"passing_by_number", by_number},
        {"mean_particle_volume_m3", target->mean_volume()},
        // Kolmogorov–Smirnov distances over all diameters, not only the table's.
        {"max_difference_by_mass", size_curve_distance(p.radius, p.density, *target, SizeDistribution::Basis::mass)},
        {"max_difference_by_number",
         size_curve_distance(p.radius, p.density, *target, SizeDistribution::Basis::number)}};
  }
  return j;
}

/// psd.csv: the curve of the current specimen at 61 log-spaced diameters and the target's, with
/// the target (by mass and by number) when there is one; the input of the `psd` figure.
void write_size_curve(const std::filesystem::path& path, const Simulation& sim, const nlohmann::json& stages) {
  const auto& p = sim.particles;
  if (p.empty()) return;
  const auto target = target_size_distribution(stages);
  const auto [r_min, r_max] = std::minmax_element(p.radius.begin(), p.radius.end());
  double lo = *r_min, hi = *r_max;
  if (target) lo = std::min(lo, target->min_radius()), hi = std::max(hi, target->max_radius());
  std::vector<double> diameters = log_spaced(2.0 * lo, 2.0 * hi, 61);
  if (target)
    for (const double r : target->radii()) diameters.push_back(2.0 * r);
  std::sort(diameters.begin(), diameters.end());
  diameters.erase(std::unique(diameters.begin(), diameters.end()), diameters.end());
  const SizeCurve c = size_curve(p.radius, p.density, diameters);
  std::string out = target ? "diameter_m,passing_by_mass,passing_by_number,target_by_mass,target_by_number\n"
                           : "diameter_m,passing_by_mass,passing_by_number\n";
  for (std::size_t k = 0; k < diameters.size(); ++k) {
    out += fmt::format("{:.9e},{:.6f},{:.6f}", diameters[k], c.by_mass[k], c.by_number[k]);
    if (target)
      out += fmt::format(",{:.6f},{:.6f}", target->passing_by_mass(0.5 * diameters[k]),
                         target->passing_by_number(0.5 * diameters[k]));
    out += '\n';
  }
  write_file_atomically(path, out);
}

nlohmann::json specimen_summary(const Simulation& sim, const nlohmann::json& stages) {
  const auto& p = sim.particles;
  const double volume = container_volume(sim);
  const double porosity = specimen_porosity(sim);
  std::size_t ball_wall = 0;
  for (const auto& w : sim.walls) ball_wall += w.touching;
  const std::size_t ball_ball = sim.touching_contacts() - ball_wall;
  std::size_t floaters = 0;
  for (const auto& st : stages)
    if (st.contains("floaters_removed")) floaters += st["floaters_removed"].get<std::size_t>();
  nlohmann::json axes = nlohmann::json::object();
  const char* axis_names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t w = 0; w < sim.walls.size(); ++w)
      if (sim.walls[w].is_plane() && std::abs(sim.walls[w].normal[k]) > 1.0 - 1e-12) {
        sum += sim.wall_stress(w);
        ++n;
      }
    if (n > 0) axes[axis_names[k]] = sum / n;
  }
  for (std::size_t w = 0; w < sim.walls.size(); ++w)
    if (!sim.walls[w].is_plane()) axes[sim.walls[w].name] = sim.wall_stress(w);
  const double np = static_cast<double>(p.size());
  // Away from the walls by the largest grain diameter: the wall layers are looser than the bulk.
  const double inset = p.size() > 0 ? 2.0 * *std::max_element(p.radius.begin(), p.radius.end()) : 0.0;
  const double interior = interior_porosity(sim, inset);
  nlohmann::json j{{"particles", p.size()},
                   {"porosity", std::isnan(porosity) ? nlohmann::json(nullptr) : nlohmann::json(porosity)},
                   {"interior_porosity", std::isnan(interior) ? nlohmann::json(nullptr) : nlohmann::json(interior)},
                   {"interior_inset_m", inset},
                   {"container_volume_m3", volume},
                   {"coordination_number", np > 0 ? (2.0 * static_cast<double>(ball_ball) + static_cast<double>(ball_wall)) / np : 0.0},
                   {"coordination_number_ball_ball", np > 0 ? 2.0 * static_cast<double>(ball_ball) / np : 0.0},
                   {"floaters_removed", floaters},
                   {"bonds_installed", sim.bonds.size()},
                   {"wall_stress_by_axis_Pa", axes},
                   {"size_distribution", size_distribution_summary(sim, stages)}};
  return j;
}

/// What a resume must share with the run that wrote its checkpoint: the resolved scenario but its
/// [output] table and the vtk stages' encoding (intervals and file settings may change between
/// the two). For a checkpoint of an older format, the defaults that format's dembreak did not yet
/// write are left out: before format 7, `material.contact_law` (the linear law was the only one).
std::string resume_identity(const toml::table& resolved, std::uint32_t written_format = checkpoint_format_version) {
  toml::table t = resolved;
  t.erase("output");
  // A resumed run's state is the checkpoint's; the specimen it began from is not read again, and
  // its path is spelt as resolved (absolute since relative paths follow the scenario file).
  t.erase("specimen");
  // How a vtk stage encodes its files changes no result, as the [output] keys do not (and
  // dembreaks before these keys wrote none).
  if (auto* stages = t["stages"].as_array())
    for (auto& stage : *stages)
      if (auto* table = stage.as_table(); table && table->get_as<std::string>("type") &&
                                          **table->get_as<std::string>("type") == "vtk")
        for (const char* key : {"format", "compress", "contacts"}) table->erase(key);
  if (written_format < 7)
    if (auto* material = t["material"].as_table())
      if (material->get_as<std::string>("contact_law") && **material->get_as<std::string>("contact_law") == "linear")
        material->erase("contact_law");
  std::ostringstream text;
  text << t;
  return text.str();
}

/// Refuses a resume whose resolved scenario differs from the writer's, quoting the first
/// differing line of each.
void check_same_scenario(const std::filesystem::path& checkpoint, const std::string& written, const std::string& now) {
  if (written.empty() || written == now) return;
  std::istringstream a(written), b(now);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga) la = "(nothing)";
    if (!gb) lb = "(nothing)";
    if (la != lb || (!ga && !gb)) break;
  }
  throw InputError(fmt::format("--resume {}: the checkpoint was written under another scenario (there `{}`, here `{}`); "
                               "resume with the same file and the same --set overrides (only [output] keys may "
                               "differ)",
                               checkpoint.string(), la, lb));
}

}  // namespace

void print_input_warnings(const Scenario& sc) {
  for (const std::string& w : sc.input_warnings) std::fprintf(stderr, "dembreak: warning: %s\n", w.c_str());
}

std::string resolved_scenario_text(const Scenario& sc) {
  std::ostringstream resolved;
  resolved << "# resolved scenario: every default filled in (defaults in SI units, given values as written)\n"
           << sc.table << '\n';
  return resolved.str();
}

nlohmann::json run_scenario(Scenario& sc, const RunOptions& options) {
  std::filesystem::create_directories(options.out_dir);
  write_file_atomically(options.out_dir / "scenario.resolved.toml", resolved_scenario_text(sc));
  print_input_warnings(sc);
  Simulation& sim = sc.prototype;
  Random rng(sc.seed);
  HistoryWriter history(options.out_dir / "history.csv", sim);
  Progress progress(options.progress);
  nlohmann::json stages = nlohmann::json::array();
  const std::string signature = stage_signature(sc);
  const std::string identity = resume_identity(sc.table);
  RunPosition resume_at;
  if (!options.resume.empty()) {
    read_checkpoint(options.resume, sim, resume_at);
    if (resume_at.stage_signature != signature)
      throw InputError(fmt::format("--resume {}: the checkpoint was written by a scenario with stages [{}], this one "
                                   "has [{}]; resume with the scenario that wrote it",
                                   options.resume.string(), resume_at.stage_signature, signature));
    if (resume_at.next_stage >= sc.stages.size())
      throw InputError(fmt::format("--resume {}: the checkpoint's next stage is {} of {}: a finished run has nothing "
                                   "to resume",
                                   options.resume.string(), resume_at.next_stage, sc.stages.size()));
    check_same_scenario(options.resume, resume_at.resolved_scenario,
                        resume_identity(sc.table, resume_at.format_version));
    std::istringstream(resume_at.rng_state) >> rng.engine();
    stages = nlohmann::json::parse(resume_at.reports_json);
    history.restore(resume_at.history_csv);
  }
  // Collections continue from the checkpoint's time (VtkCollections).
  VtkCollections collections(options.resume.empty() ? std::nullopt : std::optional<double>(sim.time));
  install_interrupt_handlers();
  // Wall-clock seconds per stage go to timing.json, apart from the reproducible outputs.
  nlohmann::json timing = nlohmann::json::array();
  for (std::size_t k = resume_at.next_stage; k < sc.stages.size(); ++k) {
    Stage& stage = *sc.stages[k];
    // Continued when it has cycled or kept progress; begun afresh otherwise.
    const bool resumed = !options.resume.empty() && k == resume_at.next_stage &&
                         (resume_at.stage_cycles > 0 || !resume_at.stage_state.empty());
    if (!resumed) {
      sim.stage_names.push_back(stage.name);
      sim.stage_index = static_cast<std::uint32_t>(sim.stage_names.size() - 1);
    }
    StageContext ctx{sim, rng, history, progress, stage.name, k, sc.stages.size(), sc.history_interval,
                     options.out_dir, 0, {}, 0.0, {}, resumed, sc.checkpoint_interval, sc.keep_checkpoints, {},
                     &collections, sc.vtk_interval, {}};
    ctx.write_vtk_frame = [&](const Simulation& model) {
      (void)write_vtk_state(model, options.out_dir, sc.vtk_frames, vtk_frame_prefix(model.step), collections);
    };
    if (resumed) {
      ctx.stage_cycles = resume_at.stage_cycles;
      ctx.stage_state = resume_at.stage_state;
      ctx.max_inertial_number = resume_at.max_inertial_number;
    }
    // Steps of this stage so far, counting those before a resume.
    const std::uint64_t step0 = sim.step - (resumed ? resume_at.stage_cycles : 0);
    ctx.save_checkpoint = [&](const std::filesystem::path& path, const nlohmann::json* finished) {
      RunPosition pos;
      pos.stage_signature = signature;
      pos.resolved_scenario = identity;
      std::ostringstream engine_state;
      engine_state << rng.engine();
      pos.rng_state = engine_state.str();
      nlohmann::json reports = stages;
      if (finished) {
        nlohmann::json r = *finished;
        r["name"] = stage.name;
        r["type"] = stage.type();
        r["steps"] = sim.step - step0;
        if (sim.step > step0) r["inertial_number_max"] = ctx.max_inertial_number;
        reports.push_back(std::move(r));
        pos.next_stage = k + 1;
      } else {
        pos.next_stage = k;
        pos.stage_cycles = ctx.stage_cycles;
        pos.stage_state = ctx.stage_state;
        pos.max_inertial_number = ctx.max_inertial_number;
      }
      pos.reports_json = reports.dump();
      pos.history_csv = history.text();
      write_checkpoint(path, sim, pos);
      history.flush_partial();
    };
    nlohmann::json report;
    const auto wall_clock_start = std::chrono::steady_clock::now();
    try {
      report = stage.run(ctx);
    } catch (const SimulationError& e) {
      const std::filesystem::path kept = options.out_dir / "failed.ckpt";
      ctx.save_checkpoint(kept, nullptr);
      throw SimulationError(fmt::format("{} (state kept in {})", e.what(), kept.string()));
    } catch (const InputError&) {
      history.flush_partial();
      throw;
    }
    report["name"] = stage.name;
    report["type"] = stage.type();
    report["steps"] = sim.step - step0;
    if (sim.step > step0) {
      report["inertial_number_max"] = ctx.max_inertial_number;
      if (ctx.max_inertial_number > quasi_static_inertial_number) {
        const std::string warning = fmt::format(
            "inertial number {:.3g} > {:g}: not quasi-static for part of the stage (docs/model.md §3.5); the "
            "walls moved too fast for the grains: slow the loading (servo max_step_fraction, ramp_cycles)",
            ctx.max_inertial_number, quasi_static_inertial_number);
        report["warnings"].push_back(warning);
        std::fprintf(stderr, "dembreak: warning: stage '%s': %s\n", stage.name.c_str(), warning.c_str());
      }
    }
    timing.push_back({{"name", stage.name},
                      {"type", stage.type()},
                      {"cycles", sim.step - step0},
                      {"particles", sim.particles.size()},
                      {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_clock_start).count()}});
    write_file_atomically(options.out_dir / "timing.json", timing.dump(2) + "\n");
    stages.push_back(std::move(report));
    // After every stage, so that a later `figure` stage plots the specimen as it is then.
    write_size_curve(options.out_dir / "psd.csv", sim, stages);
  }
  history.commit();
  write_crack_log(options.out_dir / "cracks.csv", sim);
  write_crushing_log(options.out_dir / "crushing.csv", sim);

  nlohmann::json walls = nlohmann::json::object();
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    const auto& wall = sim.walls[w];
    nlohmann::json entry{{"stress_Pa", sim.wall_stress(w)},
                         {"force_N", {wall.force.x, wall.force.y, wall.force.z}},
                         {"contacts", wall.touching}};
    if (wall.is_plane())
      entry["position_m"] = {wall.point.x, wall.point.y, wall.point.z};
    else
      entry["radius_m"] = wall.radius;
    if (wall.servo.active) entry["servo_target_Pa"] = wall.servo.ramp_end;
    walls[wall.name] = std::move(entry);
  }
  nlohmann::json summary{
      {"format_version", summary_format_version},
      {"dembreak_version", build::version},
      {"build", {{"git_revision", build::git_revision}, {"build_type", build::build_type}, {"compiler", build::compiler},
                 {"flags", build::flags}}},
      {"provenance", provenance(resolved_scenario_text(sc), sim, stages)},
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
      {"crushing", crushing_summary(sim)},
      {"specimen", specimen_summary(sim, stages)},
      {"stages", stages},
  };
  // Only when there are some, so that the summaries of plausible scenarios stay as they were.
  if (!sc.input_warnings.empty()) summary["input_warnings"] = sc.input_warnings;
  // Only when some ball is held, so that the summaries of scenarios without one stay as they were.
  if (std::any_of(sim.particles.flags.begin(), sim.particles.flags.end(),
                  [](std::uint8_t f) { return has_flag(f, ParticleFlag::fixed_velocity); }))
    summary["prescribed"] = prescribed_summary(sim);
  // The last breakout analysis (docs/model.md §9) also at the top level.
  for (const auto& st : stages)
    if (st.contains("breakout")) summary["breakout"] = st["breakout"];
  // The last triaxial stage's peaks and Mohr–Coulomb fit also at the top level.
  for (const auto& st : stages)
    if (st.contains("triaxial")) summary["triaxial"] = st["triaxial"];
  write_file_atomically(options.out_dir / "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace dembreak
