#pragma once
// What the stages share: cycling (run_cycles, with its checks, history rows, frames, checkpoints
// and interrupts), cycling to equilibrium (docs/model.md §4.4, §5.5), and the plotting scripts of
// tools/ that the figure stage and the sweep's figures run.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "region/Region.h"
#include "stage/Stage.h"

namespace dembreak {

class Config;

/// R_unb is checked every this many cycles of a stage (docs/model.md §5.5).
inline constexpr std::uint64_t ratio_check_interval = 100;
/// The most cycles a stage's `steps` may ask for.
inline constexpr std::int64_t max_stage_steps = std::int64_t{1} << 40;

/// Cycles `steps` (or until R_unb < until_ratio; ctx.unbalanced_ratio if set), recording history
/// and progress.
/// Returns the cycles run.
std::uint64_t run_cycles(StageContext& ctx, std::uint64_t steps, double until_ratio);

struct EquilibriumCriteria {
  double tolerance = 0.005;  ///< servo walls within tolerance × σ_req (docs/model.md §4.4)
  double until_ratio = 0.01; ///< R_unb below it (docs/model.md §5.5)
  std::uint64_t max_cycles = 200'000;
};
/// Cycles until every servo ramp has finished, every servo wall meets its target and
/// R_unb < until_ratio, checked every 100 stage cycles; cycles counted from stage cycle
/// `origin`. Throws SimulationError with the reached stresses after max_cycles.
std::uint64_t equilibrate(StageContext& ctx, const EquilibriumCriteria& eq, std::uint64_t origin);
EquilibriumCriteria read_equilibrium(Config& cfg, std::uint64_t default_max_cycles);

/// A stage's `axis` key, [x, y, z] (a length; z is ignored): the vertical axis through (x, y), or
/// empty when the key is absent (the stage then takes the centre between the lateral walls).
std::optional<VerticalAxis> read_vertical_axis(Config& cfg);

/// The far field along `axis` (0 = x, 1 = y, 2 = z): the mean over the plane walls normal to it of
/// the stress each carries (compression positive, docs/model.md §4.3), or of its servo target
/// where one holds it when `servo_targets` (§4.4); empty when no plane wall is normal to it.
std::optional<double> axis_wall_stress(const Simulation& sim, int axis, bool servo_targets);

/// The plotting scripts of tools/ (plot_*.py): `../share/dembreak/tools` beside an installed
/// binary, else the source tree's tools/ (a build that was not installed).
std::filesystem::path tools_dir();
/// The Python that runs them: $DEMBREAK_PYTHON, else Debian's /usr/bin/python3 (where
/// python3-matplotlib installs), else python3 on the PATH.
std::string plot_python();

}  // namespace dembreak
