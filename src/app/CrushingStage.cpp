// Grain crushing in the scenario (docs/model.md §6): the [crushing] table, the `crushing` stage that
// switches it on or off (control runs), and the crushing log.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/HistoryWriter.h"
#include "app/Stages.h"
#include "core/Error.h"
#include "crushing/CrushingParameters.h"
#include "io/ParameterReader.h"
#include "io/AtomicFile.h"

namespace dembreak {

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

namespace {

/// Switches crushing on or off from this stage on (a control run without crushing, docs/model.md §9
/// step 2); the strengths are drawn when it is first on (CrushingModel::assign_strengths).
class CrushingStage final : public Stage {
 public:
  bool enabled = true;
  std::string type() const override { return "crushing"; }
  nlohmann::json run(StageContext& ctx) override {
    ctx.sim.crushing.settings.enabled = enabled;
    return {{"enabled", enabled}, {"crushed_so_far", ctx.sim.crushing.events.size()}};
  }
};

/// The mean stress at which given fractions of the grains had crushed: the model's grain-crushing
/// pressure, to set beside a laboratory P* (a hydrostatic test) or a far field's mean stress. Read
/// from the run's history rows (history.csv's `crushed` column against the mean of its wall
/// stresses), linear between the two rows that bracket each fraction, so its resolution is the
/// history interval.
class CrushingOnsetStage final : public Stage {
 public:
  std::vector<double> fractions{0.01, 0.1};
  std::string type() const override { return "crushing_onset"; }
  nlohmann::json run(StageContext& ctx) override {
    const std::string& text = ctx.history.text();
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    std::vector<std::size_t> stress_columns;
    std::size_t crushed_column = 0, step_column = 0, column = 0;
    for (std::size_t s0 = 0, e; s0 <= line.size(); s0 = e + 1, ++column) {
      e = std::min(line.find(',', s0), line.size());
      const std::string header = line.substr(s0, e - s0);
      if (header.rfind("stress_", 0) == 0) stress_columns.push_back(column);
      if (header == "crushed") crushed_column = column;
      if (header == "step") step_column = column;
    }
    if (stress_columns.empty() || crushed_column == 0)
      throw InputError(fmt::format("stage '{}': history.csv has no wall stress or crushed columns: the run needs "
                                   "walls and history rows ([output] history_interval > 0)",
                                   ctx.stage_name));
    struct Row {
      double step, mean_stress, crushed;
    };
    std::vector<Row> rows;
    std::vector<std::string> fields;
    while (std::getline(in, line)) {
      fields.clear();
      for (std::size_t s0 = 0, e; s0 <= line.size(); s0 = e + 1) {
        e = std::min(line.find(',', s0), line.size());
        fields.push_back(line.substr(s0, e - s0));
      }
      double mean = 0.0;
      for (const std::size_t c : stress_columns) mean += std::stod(fields.at(c));
      rows.push_back({std::stod(fields.at(step_column)), mean / static_cast<double>(stress_columns.size()),
                      std::stod(fields.at(crushed_column))});
    }
    const double grains = static_cast<double>(ctx.sim.particles.size());
    nlohmann::json onset = nlohmann::json::array();
    for (const double f : fractions) {
      nlohmann::json e{{"fraction", f}, {"crushed", f * grains}, {"mean_stress_Pa", nullptr}, {"step", nullptr}};
      for (std::size_t k = 0; k < rows.size(); ++k) {
        if (rows[k].crushed < f * grains) continue;
        double t = 1.0;
        if (k > 0 && rows[k].crushed > rows[k - 1].crushed)
          t = (f * grains - rows[k - 1].crushed) / (rows[k].crushed - rows[k - 1].crushed);
        const Row& lo = k > 0 ? rows[k - 1] : rows[k];
        e["mean_stress_Pa"] = lo.mean_stress + t * (rows[k].mean_stress - lo.mean_stress);
        e["step"] = lo.step + t * (rows[k].step - lo.step);
        break;
      }
      onset.push_back(e);
    }
    return {{"grains", ctx.sim.particles.size()},
            {"crushed", ctx.sim.crushing.events.size()},
            {"history_rows", rows.size()},
            {"onset", onset}};
  }
};

}  // namespace

std::unique_ptr<Stage> make_crushing_stage(const std::string& type, Config& cfg) {
  if (type == "crushing_onset") {
    auto s = std::make_unique<CrushingOnsetStage>();
    if (cfg.has("fractions")) s->fractions = cfg.quantity_list("fractions", Dimension::dimensionless, {0.0, 1.0, true, false});
    return s;
  }
  if (type != "crushing") return nullptr;
  auto s = std::make_unique<CrushingStage>();
  s->enabled = cfg.boolean("enabled", true);
  return s;
}

}  // namespace dembreak
