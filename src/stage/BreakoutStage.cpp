// The `breakout` stage: docs/model.md §9 on the pre-drilling state P (a checkpoint saved earlier in
// the run) and the current state F, with its summary block and the files for the figures.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <unordered_set>

#include "breakout/BreakoutAnalysis.h"
#include "breakout/BreakoutParameterTable.h"
#include "checkpoint/Checkpoint.h"
#include "core/Error.h"
#include "io/AtomicFile.h"
#include "io/JsonFile.h"
#include "io/ParameterReader.h"
#include "measure/Measurement.h"
#include "specimen/SpecimenMetrics.h"
#include "stage/DamageEvents.h"
#include "stage/StageParameters.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

using breakout::BreakoutParameters;
using breakout::BreakoutResult;

/// Mid-plane between the platens (walls facing ±z), or of the domain.
double mid_height(const Simulation& sim) {
  double lo = sim.domain.lo.z, hi = sim.domain.hi.z;
  for (const auto& w : sim.walls) {
    if (!w.is_plane()) continue;
    if (w.normal.z > 1.0 - 1e-12) lo = w.point.z;
    if (w.normal.z < -1.0 + 1e-12) hi = w.point.z;
  }
  return 0.5 * (lo + hi);
}

breakout::StateInput state_of(const Simulation& sim) {
  breakout::StateInput s;
  const auto& p = sim.particles;
  s.particles.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) s.particles.push_back({p.id[i], p.position[i], p.radius[i]});
  s.height = specimen_height(sim);
  return s;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// The control run of docs/model.md §9 step 2: the same case with bond failure and crushing
/// disabled, whose largest Δφ inside the window sets the floor of the compaction threshold.
struct ControlRun {
  std::string summary;
  double max_delta_porosity_in_window = 0.0;
};

/// Reads the `breakout` block of a control run's summary.json (`path`, or a folder holding it) and
/// checks that it is a control run analysed like this one. `analysis` is this stage's block of
/// analysis parameters (analysis_parameters()).
ControlRun read_control_run(const std::string& path, const nlohmann::json& analysis) {
  namespace fs = std::filesystem;
  fs::path file = path;
  if (fs::is_directory(file)) file /= "summary.json";
  const nlohmann::json summary = read_json_file(file);
  if (!summary.contains("breakout") || !summary["breakout"].is_object())
    throw InputError(fmt::format("'{}' has no breakout block: run the control case with its breakout stage",
                                 file.string()));
  const nlohmann::json& b = summary["breakout"];
  for (const char* key : {"max_delta_porosity_in_window", "crushed_total", "broken_bonds_tension", "broken_bonds_shear"})
    if (!b.contains(key) || !b[key].is_number())
      throw InputError(fmt::format("'{}': breakout.{} is missing or not a number", file.string(), key));
  const auto crushed = b["crushed_total"].get<std::int64_t>();
  const auto broken = b["broken_bonds_tension"].get<std::int64_t>() + b["broken_bonds_shear"].get<std::int64_t>();
  if (crushed != 0 || broken != 0)
    throw InputError(fmt::format("'{}' is not a control run: {} grains crushed and {} bonds broke after its pre-drilling "
                                 "state (a control run disables crushing and bond failure, docs/model.md §9 step 2)",
                                 file.string(), crushed, broken));
  if (b.contains("analysis") && b["analysis"].is_object())
    for (const auto& [key, value] : analysis.items()) {
      const auto it = b["analysis"].find(key);
      if (it == b["analysis"].end()) continue;
      const bool same = value.is_number() && it->is_number()
                            ? std::abs(value.get<double>() - it->get<double>()) <= 1e-9 * std::abs(value.get<double>())
                            : value == *it;
      if (!same)
        throw InputError(fmt::format("'{}' was analysed with {} = {}, this stage with {}: its Δφ field is not comparable",
                                     file.string(), key, it->dump(), value.dump()));
    }
  return {file.string(), b["max_delta_porosity_in_window"].get<double>()};
}

class BreakoutStage final : public Stage {
 public:
  std::string pre_drill;
  double radius = 0.0;
  std::optional<VerticalAxis> axis;
  std::optional<double> initial_porosity;
  std::optional<double> section_z;
  BreakoutParameters params;
  std::optional<std::string> control;
  double control_factor = 2.0;
  std::string density_file, cells_file, section_file, damage_file, report_file;

  std::string type() const override { return "breakout"; }

  nlohmann::json run(StageContext& ctx) override {
    const Simulation& sim = ctx.sim;
    const std::filesystem::path path = ctx.out_dir / pre_drill;
    if (!std::filesystem::exists(path))
      throw InputError(fmt::format(
          "stage '{}': pre_drill = \"{}\": no such file ({}); save the pre-drilling state earlier in this run with a "
          "`save` stage, file = \"{}\", after the far-field servo and before `drill` (docs/model.md §9 step 0)",
          name, pre_drill, path.string(), pre_drill));
    Simulation pre;
    RunPosition ignored;
    try {
      read_checkpoint(path, pre, ignored);
    } catch (const InputError& e) {
      throw InputError(fmt::format("stage '{}': pre_drill = \"{}\": cannot read the pre-drilling state: {}", name,
                                   pre_drill, e.what()));
    }
    const VerticalAxis c = axis ? *axis : lateral_extent(sim).centre();

    BreakoutParameters used = params;
    std::optional<ControlRun> control_run;
    if (control) {
      try {
        control_run = read_control_run(*control, analysis_parameters());
      } catch (const InputError& e) {
        throw InputError(fmt::format("stage '{}': control = \"{}\": {}", name, *control, e.what()));
      }
      used.threshold = std::max(params.threshold, control_factor * control_run->max_delta_porosity_in_window);
    }

    breakout::BreakoutInput in;
    in.axis = c;
    in.hole_radius = radius;
    // Cells inside both states' lateral walls, so every cell is rock in P and in F.
    const auto bp = lateral_extent(pre).box, bf = lateral_extent(sim).box;
    in.x_lo = std::max(bp[0], bf[0]);
    in.y_lo = std::max(bp[1], bf[1]);
    in.x_hi = std::min(bp[2], bf[2]);
    in.y_hi = std::min(bp[3], bf[3]);
    in.pre_drill = state_of(pre);
    in.final_state = state_of(sim);
    in.bond_breaks = bond_break_events(sim);
    in.crushing = crushing_events(sim);
    in.pre_drill_step = pre.step;
    in.stage_names = sim.stage_names;
    BreakoutResult r;
    try {
      r = breakout::analyse_breakout(in, used);
    } catch (const InputError& e) {
      throw InputError(fmt::format("stage '{}': radius = {} m, pre_drill = \"{}\": {}", name, radius, pre_drill,
                                   e.what()));
    }
    const double phi0 = initial_porosity ? *initial_porosity : specimen_porosity(pre);
    const double inset =
        pre.particles.size() > 0 ? 2.0 * *std::max_element(pre.particles.radius.begin(), pre.particles.radius.end()) : 0.0;
    const double phi_interior = interior_porosity(pre, inset);

    write_cells(ctx, r);
    write_density(ctx, r);
    const double z_section = section_z ? *section_z : mid_height(sim);
    write_section(ctx, in, z_section);
    write_damage(ctx, in);

    nlohmann::json block = report(r, in, phi0, phi_interior, used);
    // The far field the servo walls hold in F, mean of each axis' walls (figure captions, tables).
    nlohmann::json far_field = nlohmann::json::object();
    constexpr const char* axis_names[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      if (const auto stress = axis_wall_stress(sim, k, false)) far_field[axis_names[k]] = *stress;
    block["far_field_Pa"] = far_field;
    if (control_run)
      block["threshold_from_control"] = {{"summary", control_run->summary},
                                         {"max_delta_porosity_in_window", control_run->max_delta_porosity_in_window},
                                         {"factor", control_factor},
                                         {"threshold_set", params.threshold}};
    nlohmann::json file_report = block;
    file_report["geometry"] = {{"axis_m", {c.x, c.y}},
                               {"hole_radius_m", radius},
                               {"extent_m", {in.x_lo, in.y_lo, in.x_hi, in.y_hi}},
                               {"section_z_m", z_section},
                               {"cell_size_m", used.cell_size},
                               {"window_half_width_deg", used.window_half_width_deg}};
    file_report["files"] = {{"bond_density", density_file},
                            {"porosity_cells", cells_file},
                            {"cross_section", section_file},
                            {"damage", damage_file}};
    write_file_atomically(ctx.out_dir / report_file, file_report.dump(2) + "\n");
    return {{"breakout", block},
            {"files",
             {{"report", report_file},
              {"bond_density", density_file},
              {"porosity_cells", cells_file},
              {"cross_section", section_file},
              {"damage", damage_file}}}};
  }

 private:
  /// What makes two runs' Δφ fields comparable: a control run must share them (read_control_run).
  nlohmann::json analysis_parameters() const {
    return {{"hole_radius_m", radius},
            {"cell_size_m", params.cell_size},
            {"smoothing_radius_m", params.smoothing_radius},
            {"window_half_width_deg", params.window_half_width_deg},
            {"hole_cells", params.exclude_cells_overlapping_hole ? "overlap" : "centre"}};
  }

  nlohmann::json report(const BreakoutResult& r, const breakout::BreakoutInput& in, double phi0, double phi_interior,
                        const BreakoutParameters& used) const {
    const auto& b = r.band;
    nlohmann::json j;
    j["band_found"] = b.found;
    if (!b.found) j["band_reason"] = b.reason;
    const auto length_or_null = [&](bool found, double v) { return found ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["length_m"] = length_or_null(b.found, b.length);
    j["length_plus_m"] = length_or_null(b.plus.found, b.plus.length);
    j["length_minus_m"] = length_or_null(b.minus.found, b.minus.length);
    j["length_over_radius"] = length_or_null(b.found, b.length / radius);
    j["width_mean_m"] = b.found ? number_or_null(b.width_mean) : nullptr;
    j["width_sd_m"] = b.found ? number_or_null(b.width_sd) : nullptr;
    j["width_stations"] = b.stations.size();
    j["band_cells"] = b.plus.cells.size() + b.minus.cells.size();
    j["components_touching_wall"] = {{"plus", b.plus.components_touching_wall},
                                     {"minus", b.minus.components_touching_wall}};
    j["band_porosity"] = b.found ? number_or_null(b.porosity_final) : nullptr;
    j["band_porosity_before"] = b.found ? number_or_null(b.porosity_pre) : nullptr;
    j["initial_porosity"] = number_or_null(phi0);
    // P away from the walls by a largest grain diameter: the bulk the band is cut from.
    j["initial_interior_porosity"] = number_or_null(phi_interior);
    j["orientation_deg"] = r.orientation.defined ? nlohmann::json(r.orientation.angle_deg) : nullptr;
    j["orientation_concentration"] = r.orientation.defined ? nlohmann::json(r.orientation.concentration) : nullptr;
    j["orientation_second_moment_deg"] =
        r.orientation.defined ? nlohmann::json(r.orientation.second_moment_angle_deg) : nullptr;
    j["orientation_eigenvalue_ratio"] = r.orientation.defined ? nlohmann::json(r.orientation.eigenvalue_ratio) : nullptr;
    j["broken_bonds_tension"] = r.tension_after;
    j["broken_bonds_shear"] = r.shear_after;
    j["crushed_total"] = r.crushed_after;
    j["crushed_in_band"] = r.crushed_in_band;
    j["broken_bonds_in_band"] = r.bonds_in_band;
    j["broken_bonds_near_band"] = r.bonds_in_band_dilated;
    j["threshold"] = used.threshold;
    j["max_delta_porosity_in_window"] = number_or_null(b.max_delta_porosity_in_window);
    j["analysis"] = analysis_parameters();
    j["band_rule"] = used.band_rule == breakout::BandRule::porosity ? "porosity" : "porosity_or_crushed";
    j["pre_drill_step"] = in.pre_drill_step;
    j["particles_deleted"] = r.deleted_particles;
    j["whole_run"] = {{"tension", r.whole_run.tension}, {"shear", r.whole_run.shear}, {"crushed", r.whole_run.crushed}};
    nlohmann::json by_stage = nlohmann::json::object();
    for (std::size_t s = 0; s < r.by_stage.size(); ++s) {
      const auto& n = r.by_stage[s];
      const std::string stage = s < in.stage_names.size() ? in.stage_names[s] : fmt::format("stage-{}", s);
      by_stage[stage] = {{"tension", n.tension}, {"shear", n.shear}, {"crushed", n.crushed}};
    }
    j["by_stage"] = by_stage;
    return j;
  }

  void write_cells(const StageContext& ctx, const BreakoutResult& r) const {
    const auto& f = r.field;
    const auto& g = f.grid;
    std::string out = "x_mm,y_mm,phi_s_pre,phi_s_final,delta_phi,compacted,band,side\n";
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t c = g.index(i, j);
        if (f.excluded[c]) continue;  // inside the hole (§9 step 1)
        const int side = r.band.found ? r.band.band_side[c] : 0;
        fmt::format_to(std::back_inserter(out), "{:.4f},{:.4f},{:.6f},{:.6f},{:.6f},{},{},{}\n", g.centre_x(i) * 1e3,
                       g.centre_y(j) * 1e3, f.porosity_pre[c], f.porosity_final[c],
                       f.porosity_pre[c] - f.porosity_final[c], int{r.band.compacted[c]}, side != 0 ? 1 : 0, side);
      }
    write_file_atomically(ctx.out_dir / cells_file, out);
  }

  void write_density(const StageContext& ctx, const BreakoutResult& r) const {
    std::string out = "s_mm,s_lo_mm,s_hi_mm,bonds,density_per_m,bonds_plus,bonds_minus\n";
    for (const auto& bin : r.density)
      fmt::format_to(std::back_inserter(out), "{:.4f},{:.4f},{:.4f},{},{:.6f},{},{}\n", 0.5 * (bin.s_lo + bin.s_hi) * 1e3,
                     bin.s_lo * 1e3, bin.s_hi * 1e3, bin.bonds, bin.density, bin.bonds_plus, bin.bonds_minus);
    write_file_atomically(ctx.out_dir / density_file, out);
  }

  /// Particles whose sphere cuts the plane z = z_section (Fig. 6's cross-section).
  void write_section(const StageContext& ctx, const breakout::BreakoutInput& in, double z_section) const {
    std::unordered_set<std::uint64_t> crushed;
    for (const auto& e : in.crushing) crushed.insert(e.particle_id);
    std::string out = "id,x_m,y_m,z_m,radius_m,crushed\n";
    for (const auto& p : in.final_state.particles)
      if (std::abs(p.position.z - z_section) < p.radius)
        fmt::format_to(std::back_inserter(out), "{},{:.9e},{:.9e},{:.9e},{:.9e},{}\n", p.id, p.position.x, p.position.y,
                       p.position.z, p.radius, crushed.count(p.id) ? 1 : 0);
    write_file_atomically(ctx.out_dir / section_file, out);
  }

  /// The damage after P: bond failures at their contact points and crushed grains at their centroids,
  /// each with its cycle as history.csv counts steps (so every row's step exceeds P's).
  void write_damage(const StageContext& ctx, const breakout::BreakoutInput& in) const {
    std::string out = "step,stage,kind,x_m,y_m,z_m\n";
    for (const auto& e : in.bond_breaks)
      if (e.step >= in.pre_drill_step)
        fmt::format_to(std::back_inserter(out), "{},{},{},{:.9e},{:.9e},{:.9e}\n", reported_step(e.step), in.stage_names.at(e.stage),
                       e.mode == breakout::BreakMode::tension ? "tension" : "shear", e.point.x, e.point.y, e.point.z);
    for (const auto& e : in.crushing)
      if (e.step >= in.pre_drill_step)
        fmt::format_to(std::back_inserter(out), "{},{},crushed,{:.9e},{:.9e},{:.9e}\n", reported_step(e.step),
                       in.stage_names.at(e.stage), e.position.x, e.position.y, e.position.z);
    write_file_atomically(ctx.out_dir / damage_file, out);
  }
};

/// The stage's own numbers beside the §9 table (breakout::breakout_parameters).
constexpr std::array<Parameter<BreakoutStage>, 2> breakout_stage_parameters{{
    {default_from(quantity_parameter("radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 1.0),
                                     "a: the hole analysed"),
                  "the last `drill` stage's `radius`; required without one"),
     &BreakoutStage::radius},
    {number_parameter("control_factor", Range::closed(1.0, 100.0), Range::closed(1.0, 10.0),
                      "with `control`: Δφ_th = max(`threshold`, this × the control's largest Δφ in the window)"),
     &BreakoutStage::control_factor},
}};
constexpr std::array<ParameterInfo, 2> breakout_optional_parameters{{
    default_from(number_parameter("initial_porosity", {0.0, 1.0, true, true}, Range::closed(0.05, 0.7),
                                  "φ0 of the report's band porosity against the initial state"),
                 "P's specimen porosity"),
    default_from(quantity_parameter("section_z", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                                    "height of the plane of `cross_section.csv`"),
                 "mid-height"),
}};

}  // namespace

std::unique_ptr<Stage> make_breakout_stage(Config& cfg, const StageSetting& setting) {
  auto s = std::make_unique<BreakoutStage>();
  s->pre_drill = cfg.string("pre_drill", "pre_drill.ckpt");
  if (s->pre_drill.empty()) cfg.fail("pre_drill", "must name the checkpoint of the pre-drilling state");
  // The hole the drill stage before it made, unless given (a different radius analyses another one).
  ParameterReader read_stage(cfg, breakout_stage_parameters, *s);
  if (setting.drilled_radius)
    read_stage("radius", *setting.drilled_radius);
  else
    s->radius = read_parameter(cfg, required(breakout_stage_parameters[0].info), std::nullopt);
  s->axis = read_vertical_axis(cfg);
  s->initial_porosity = read_parameter_if_given(cfg, breakout_optional_parameters[0]);
  s->section_z = read_parameter_if_given(cfg, breakout_optional_parameters[1]);
  // The §9 table.
  auto& p = s->params;
  ParameterReader read(cfg, breakout::breakout_parameters, p);
  read("cell_size");
  read("smoothing_radius");
  read("threshold");
  // §9 step 2: Δφ_th ≥ control_factor × the control run's largest Δφ in the window.
  if (cfg.has("control")) {
    if (cfg.string("control", std::nullopt).empty())
      cfg.fail("control", "must name a control run's summary.json or its folder");
    s->control = cfg.input_path("control", std::nullopt);
    read_stage("control_factor");
  } else if (cfg.has("control_factor")) {
    cfg.fail("control_factor", "applies only with control");
  }
  read("window");
  read("station_spacing");
  read("station_from_wall");
  read("station_before_tip");
  read("arc_sampling");
  read("bin_width");
  p.band_rule = cfg.choice("band_rule", "porosity", {"porosity", "porosity_or_crushed"}) == "porosity"
                    ? breakout::BandRule::porosity
                    : breakout::BandRule::porosity_or_crushed;
  read("wall_touch");
  p.exclude_cells_overlapping_hole = cfg.choice("hole_cells", "centre", {"centre", "overlap"}) == "overlap";
  read("lattice_spacing");
  // The column partition samples every cell on (h / δ)² columns: bounded before any allocation.
  if (p.cell_size / p.lattice_spacing > 1000.0)
    cfg.fail("lattice_spacing", fmt::format("{} m would sample each {} m cell on about {:.3g} columns; it must be at "
                                            "least cell_size / 1000",
                                            p.lattice_spacing, p.cell_size, std::pow(p.cell_size / p.lattice_spacing, 2)));
  if (p.lattice_spacing > 0.25 * p.cell_size)
    cfg.fail("lattice_spacing", fmt::format("{} m is coarser than a quarter of cell_size = {} m: the column partition "
                                            "(docs/model.md §7.3) would not resolve a cell",
                                            p.lattice_spacing, p.cell_size));
  s->density_file = cfg.output_name("density_file", "bond_density.csv");
  s->cells_file = cfg.output_name("cells_file", "porosity_cells.csv");
  s->section_file = cfg.output_name("section_file", "cross_section.csv");
  s->damage_file = cfg.output_name("damage_file", "breakout_damage.csv");
  s->report_file = cfg.output_name("report_file", "breakout.json");
  return s;
}

void describe_breakout_stage_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`breakout`", breakout_stage_parameters);
  describe_parameters(rows, "`breakout`", breakout_optional_parameters);
}

}  // namespace dembreak
