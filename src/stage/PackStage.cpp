// The `pack` stage: random insertion of balls into a box or a cylinder (docs/model.md §5.1 step 2),
// with the grain-size law it drew from in its report.
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/Error.h"
#include "io/ParameterReader.h"
#include "io/RunFiles.h"
#include "specimen/RandomPacking.h"
#include "specimen/SpecimenParameters.h"
#include "stage/Interrupt.h"
#include "stage/StageParameters.h"
#include "stage/StageProgress.h"
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

class PackStage final : public Stage {
 public:
  PackSettings settings;
  std::uint64_t max_particles = 10'000'000;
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
      const std::filesystem::path file = ctx.out_dir / run_files::interrupted_checkpoint;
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

constexpr std::array<Parameter<PackStage>, 1> pack_stage_parameters{{
    {count_parameter("max_particles", Range::at_least(1.0), Range::closed(1.0, 1e8),
                     "a pack expected to create more balls (about 1.5 kB each) is refused before allocating"),
     &PackStage::max_particles},
}};

}  // namespace

std::unique_ptr<Stage> make_pack_stage(Config& cfg, const StageSetting& setting) {
  const Simulation& sim = setting.sim;
  const MaterialDefaults& material = setting.material;
  auto s = std::make_unique<PackStage>();
  auto& p = s->settings;
  ParameterReader read_pack(cfg, pack_parameters, p);
  read_pack.vector("region_lo", sim.domain.lo);
  read_pack.vector("region_hi", sim.domain.hi);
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
      const std::vector<double> diameters = read_list_parameter(t, size_distribution_parameters[0]);
      const std::vector<double> passing = read_list_parameter(t, size_distribution_parameters[1]);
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
  ParameterReader(cfg, pack_stage_parameters, *s)("max_particles");
  const std::uint64_t max_particles = s->max_particles;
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
  return s;
}

void describe_pack_stage_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`pack`", pack_stage_parameters);
  describe_parameters(rows, "`pack` `size_distribution`", size_distribution_parameters);
}

}  // namespace dembreak
