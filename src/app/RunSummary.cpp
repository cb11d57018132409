// The outputs of a finished run (app/RunSummary.h): summary.json, the crack and crushing logs, and
// the grain-size curve psd.csv.
#include "app/RunSummary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "Version.h"
#include "app/ParameterReference.h"
#include "app/Provenance.h"
#include "io/AtomicFile.h"
#include "io/RunFiles.h"
#include "specimen/SizeDistribution.h"
#include "specimen/SpecimenMetrics.h"

namespace dembreak {

namespace {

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

/// crushing.csv: one row per crushing event.
void write_crushing_log(const std::filesystem::path& path, const Simulation& sim) {
  std::string out = "step,stage,particle_id,x_m,y_m,z_m,radius_m,sigma_ch_Pa,strength_Pa\n";
  // The cycle of the crushing as history.csv counts it; σ_ch and σ_crush in full double precision
  // (a row holds σ_ch ≥ σ_crush, docs/model.md §6.1).
  for (const CrushEvent& e : sim.crushing.events)
    out += fmt::format("{},{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.17g},{:.17g}\n", reported_step(e.step), sim.stage_names.at(e.stage), e.id,
                       e.position.x, e.position.y, e.position.z, e.radius, e.sigma_ch, e.strength);
  write_file_atomically(path, out);
}

nlohmann::json crushing_summary(const Simulation& sim) {
  nlohmann::json by_stage = nlohmann::json::object();
  for (const CrushEvent& e : sim.crushing.events) {
    auto& count = by_stage[sim.stage_names.at(e.stage)];
    count = (count.is_null() ? 0 : count.get<std::size_t>()) + 1;
  }
  return {{"enabled", sim.crushing.settings.enabled},
          {"crushed", sim.crushing.events.size()},
          {"crushed_by_stage", by_stage}};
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

}  // namespace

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

nlohmann::json write_run_summary(const Scenario& sc, const std::filesystem::path& out_dir,
                                 const nlohmann::json& stages) {
  const Simulation& sim = sc.prototype;
  write_crack_log(out_dir / run_files::crack_log, sim);
  write_crushing_log(out_dir / run_files::crushing_log, sim);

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
      {"settings_at_end", settings_at_end(sim)},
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
  write_file_atomically(out_dir / "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace dembreak
