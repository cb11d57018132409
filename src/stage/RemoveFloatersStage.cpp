// The `remove_floaters` stage: balls with too few contacts deleted in passes, each followed by
// re-equilibration (docs/model.md §5.1 step 5).
#include <algorithm>
#include <array>

#include "io/ParameterReader.h"
#include "specimen/SpecimenMetrics.h"
#include "stage/Progress.h"
#include "stage/StageParameters.h"
#include "stage/StageProgress.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

class RemoveFloatersStage final : public Stage {
 public:
  std::uint32_t min_contacts = 3;
  std::uint64_t max_passes = 3;
  std::uint64_t pass_cycles = 0;  ///< > 0: re-equilibrate each pass for exactly this many cycles
  double gap_tolerance = 0.0;     ///< pairs within this gap / smaller radius count as contacts
  EquilibriumCriteria eq;

  std::string type() const override { return "remove_floaters"; }
  nlohmann::json run(StageContext& ctx) override {
    Simulation& sim = ctx.sim;
    FloaterProgress removal = ctx.stage_state.load<FloaterProgress>();
    auto& pass = removal.passes_begun;
    auto& removed = removal.balls_removed;
    auto& origin = removal.pass_began_at;
    bool resuming = ctx.resumed && pass > 0;
    ctx.progress.begin_stage(ctx.stage_name, 0);
    std::size_t left_after_passes = 0;
    for (;;) {
      if (!resuming) {
        if (pass == max_passes) {
          // The passes are used up: delete what is left, and what that leaves short of
          // contacts, so that no ball with fewer than min_contacts remains.
          left_after_passes = prune_floaters(sim, min_contacts, true, gap_tolerance);
          removed += left_after_passes;
          break;
        }
        // One sweep per pass: re-equilibration gives the neighbours of a deleted ball the
        // chance to regain contacts before they are judged.
        const std::size_t n = prune_floaters(sim, min_contacts, false, gap_tolerance);
        removed += n;
        ++pass;
        if (n == 0) break;
        // Kept before the time step, which refuses a model left without balls (failed.ckpt).
        ctx.stage_state.store(removal);
        sim.update_time_step();
        origin = ctx.stage_cycles;
      }
      resuming = false;
      ctx.stage_state.store(removal);
      if (pass_cycles > 0)
        run_cycles(ctx, origin + pass_cycles - ctx.stage_cycles, 0.0);
      else
        equilibrate(ctx, eq, origin);
    }
    ctx.progress.end_stage();
    const auto count = contact_counts(sim, gap_tolerance);
    const std::uint32_t fewest = count.empty() ? 0 : *std::min_element(count.begin(), count.end());
    return {{"floaters_removed", removed},
            {"fewest_contacts_after", fewest},
            {"passes", pass},
            {"removed_after_last_pass", left_after_passes},
            {"cycles", ctx.stage_cycles},
            {"particles", sim.particles.size()},
            {"unbalanced_ratio", sim.unbalanced_force_ratio()}};
  }
};

/// The remove_floaters stage's numeric parameters (docs/model.md §5.1 step 5), described once:
/// the defaults are RemoveFloatersStage's initializers.
constexpr std::array<Parameter<RemoveFloatersStage>, 4> remove_floaters_parameters{{
    {count_parameter("min_contacts", Range::closed(1.0, 100.0), Range::closed(1.0, 12.0),
                     "a ball with fewer contacts than this is a floater (§5.1 step 5: 3)"),
     &RemoveFloatersStage::min_contacts},
    {count_parameter("max_passes", Range::closed(1.0, 1000.0), Range::closed(1.0, 100.0),
                     "passes of deletion and re-equilibration; after the last, what is left is removed"),
     &RemoveFloatersStage::max_passes},
    {count_parameter("pass_cycles", Range::closed(0.0, 1099511627776.0), Range::closed(0.0, 1e7),
                     "> 0: re-equilibrate each pass for exactly this many cycles (else to the criteria)"),
     &RemoveFloatersStage::pass_cycles},
    {number_parameter("gap_tolerance", Range::closed(0.0, 1.0), Range::closed(0.0, 0.1),
                      "pairs within this gap over the smaller radius count as contacts (§5.1 step 5: 0)"),
     &RemoveFloatersStage::gap_tolerance},
}};

}  // namespace

std::unique_ptr<Stage> make_remove_floaters_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<RemoveFloatersStage>();
  ParameterReader read(cfg, remove_floaters_parameters, *s);
  read("min_contacts");
  read("max_passes");
  read("pass_cycles");
  // docs/model.md §5.1 step 5 counts contacts with U_n > 0 (tolerance 0); a tolerance also counts
  // near contacts, which a frictionless packing near jamming opens and closes all the time.
  read("gap_tolerance");
  s->eq = read_equilibrium(cfg, 200'000);
  return s;
}

void describe_remove_floaters_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`remove_floaters`", remove_floaters_parameters);
}

}  // namespace dembreak
