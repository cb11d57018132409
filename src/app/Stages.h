#pragma once
#include <memory>
#include <optional>

#include "app/MaterialParameters.h"
#include "app/Scenario.h"

namespace dembreak {

struct MaterialDefaults {
  double density = MaterialSettings{}.density;
  double friction = MaterialSettings{}.friction;
};

/// Builds a stage from its table; `sim` carries the global settings (domain, material, walls);
/// `drilled_radius` is the hole of the last drill stage before it (a breakout stage's default).
std::unique_ptr<Stage> make_stage(Config& cfg, const Simulation& sim, const MaterialDefaults& material,
                                  std::size_t index, std::optional<double> drilled_radius = std::nullopt);

/// Appends the described parameters of the borehole stages (drill) to the scenario reference.
void describe_borehole_parameters(std::vector<DescribedParameter>& rows);
/// … of the expand stage.
void describe_expand_parameters(std::vector<DescribedParameter>& rows);
/// … of the remove_floaters stage (beside the equilibrium criteria it shares with servo).
void describe_remove_floaters_parameters(std::vector<DescribedParameter>& rows);

/// R_unb is checked every this many cycles of a stage (docs/model.md §5.5).
inline constexpr std::uint64_t ratio_check_interval = 100;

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
/// place, prescribe, servo, remove_floaters, friction, bond_strength, save; nullptr for other
/// types. `index` is the stage's position in the scenario.
std::unique_ptr<Stage> make_genesis_stage(const std::string& type, Config& cfg, const Simulation& sim,
                                          const MaterialDefaults& material, std::size_t index);
/// drill, measure; nullptr for other types.
std::unique_ptr<Stage> make_borehole_stage(const std::string& type, Config& cfg, const Simulation& sim);
/// breakout (BreakoutStage.cpp), vtk and forces (VtkStage.cpp); nullptr for other types.
/// `drilled_radius`: the breakout's default hole radius (the last drill stage's).
std::unique_ptr<Stage> make_breakout_stage(const std::string& type, Config& cfg, const Simulation& sim,
                                           std::optional<double> drilled_radius);
std::unique_ptr<Stage> make_vtk_stage(const std::string& type, Config& cfg, const Simulation& sim);

/// triaxial (TriaxialStage.cpp); nullptr for other types.
std::unique_ptr<Stage> make_triaxial_stage(const std::string& type, Config& cfg, const Simulation& sim);

/// crushing; nullptr for other types.
std::unique_ptr<Stage> make_crushing_stage(const std::string& type, Config& cfg);
/// The [crushing] table (docs/model.md §6); every key has a default.
void parse_crushing(Config cfg, CrushingSettings& settings);
/// crushing.csv: one row per crushing event (step,stage,particle_id,x_m,y_m,z_m,radius_m,sigma_ch_Pa,strength_Pa).
void write_crushing_log(const std::filesystem::path& path, const Simulation& sim);
nlohmann::json crushing_summary(const Simulation& sim);

/// The plotting scripts of tools/ (plot_*.py): `../share/dembreak/tools` beside an installed
/// binary, else the source tree's tools/ (a build that was not installed).
std::filesystem::path tools_dir();
/// The Python that runs them: $DEMBREAK_PYTHON, else Debian's /usr/bin/python3 (where
/// python3-matplotlib installs), else python3 on the PATH.
std::string plot_python();

/// Cycles `steps` (or until R_unb < until_ratio; ctx.unbalanced_ratio if set), recording history
/// and progress.
/// Returns the cycles run.
std::uint64_t run_cycles(StageContext& ctx, std::uint64_t steps, double until_ratio);

}  // namespace dembreak
