// Grain crushing in the scenario (physics.md §6): the [crushing] table, the `crushing` stage that
// switches it on or off (control runs), and the crushing log.
#include <fmt/format.h>

#include "app/Stages.h"
#include "io/AtomicFile.h"

namespace dembreak {

void parse_crushing(Config cfg, CrushingSettings& s) {
  s.enabled = cfg.boolean("enabled", false);
  const std::string dist = cfg.choice("strength_distribution", "weibull", {"weibull", "constant", "normal"});
  s.distribution = dist == "weibull"    ? CrushStrengthDistribution::weibull
                   : dist == "constant" ? CrushStrengthDistribution::constant
                                        : CrushStrengthDistribution::normal;
  s.mean_strength = cfg.quantity("mean_strength", Dimension::stress, 60e6, Range::positive());
  s.weibull_modulus = cfg.number("weibull_modulus", 3.0, Range::positive());
  s.strength_sd = cfg.quantity("strength_sd", Dimension::stress, 15e6, Range::non_negative());
  s.strength_min = cfg.quantity("strength_min", Dimension::stress, 5e6, Range::non_negative());
  if (s.distribution == CrushStrengthDistribution::normal && !(s.strength_min < s.mean_strength))
    cfg.fail("strength_min", fmt::format("{} Pa must lie below mean_strength = {} Pa (the normal distribution is "
                                         "truncated there)",
                                         s.strength_min, s.mean_strength));
  s.size_effect = cfg.boolean("size_effect", false);
  if (s.size_effect && s.distribution != CrushStrengthDistribution::weibull)
    cfg.fail("size_effect", fmt::format("applies to strength_distribution = \"weibull\" only, not \"{}\"", dist));
  s.reference_diameter = cfg.quantity("reference_diameter", Dimension::length, 1.7e-3, Range::positive());
  s.force = cfg.choice("crush_force", "total", {"total", "linear_only"}) == "total" ? CrushForce::total
                                                                                  : CrushForce::linear_only;
  s.crushed_stiffness_factor = cfg.number("crushed_stiffness_factor", 0.5, {0.0, 1.0, true, false});
  s.crushed_radius_factor = cfg.number("crushed_radius_factor", 1.0, {0.0, 1.0, true, false});
  const std::string recovery = cfg.choice("recovery", "relative", {"relative", "absolute", "none"});
  s.recovery = recovery == "relative"   ? CrushRecovery::relative
               : recovery == "absolute" ? CrushRecovery::absolute
                                        : CrushRecovery::none;
  s.recovery_porosity_drop = cfg.number("recovery_porosity_drop", 0.015, {0.0, 1.0, true, false});
  s.recovery_porosity_initial = cfg.number("recovery_porosity_initial", 0.34, {0.0, 1.0, true, true});
  s.recovery_porosity_min = cfg.number("recovery_porosity_min", 0.325, {0.0, 1.0, false, true});
  if (s.recovery == CrushRecovery::absolute && !(s.recovery_porosity_min < s.recovery_porosity_initial))
    cfg.fail("recovery_porosity_min", fmt::format("{} must lie below recovery_porosity_initial = {}",
                                                  s.recovery_porosity_min, s.recovery_porosity_initial));
  s.local_porosity_radius = cfg.quantity("local_porosity_radius", Dimension::length, 3e-3, Range::positive());
  s.lattice_spacing = cfg.quantity("lattice_spacing", Dimension::length, 1e-4, Range::positive());
  if (!(s.lattice_spacing < s.local_porosity_radius))
    cfg.fail("lattice_spacing", fmt::format("{} m must be below local_porosity_radius = {} m", s.lattice_spacing,
                                            s.local_porosity_radius));
  s.check_interval = static_cast<std::uint64_t>(cfg.integer("check_interval", 500, 1, std::int64_t{1} << 40));
  s.scales_bonds = cfg.boolean("crush_scales_bonds", false);
  s.breaks_bonds = cfg.boolean("crush_breaks_bonds", false);
  cfg.finish();
}

void write_crushing_log(const std::filesystem::path& path, const Simulation& sim) {
  std::string out = "step,stage,particle_id,x,y,z,radius,sigma_ch,strength\n";
  for (const CrushEvent& e : sim.crushing.events)
    out += fmt::format("{},{},{},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e}\n", e.step, sim.stage_names.at(e.stage), e.id,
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

/// Switches crushing on or off from this stage on (a control run without crushing, physics.md §9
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

}  // namespace

std::unique_ptr<Stage> make_crushing_stage(const std::string& type, Config& cfg) {
  if (type != "crushing") return nullptr;
  auto s = std::make_unique<CrushingStage>();
  s->enabled = cfg.boolean("enabled", true);
  return s;
}

}  // namespace dembreak
