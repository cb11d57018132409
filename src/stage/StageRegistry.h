#pragma once
// Building stages from their [[stages]] tables: one factory per stage type, each in its stage's
// file (stage/<Type>Stage.cpp), listed by name in the one table of StageRegistry.cpp.
#include <cstddef>
#include <memory>
#include <optional>

#include "io/Config.h"
#include "stage/Stage.h"

namespace dembreak {

/// The defaults of a stage's grain density and friction: the scenario's [material] values (the
/// parser fills them, from MaterialSettings' defaults when the model comes from a specimen).
struct MaterialDefaults {
  double density = 0.0;
  double friction = 0.0;
};

/// Where a stage stands in its scenario, which some stages' keys default from or are checked
/// against.
struct StageSetting {
  const Simulation& sim;  ///< the global settings (domain, material, walls)
  MaterialDefaults material;
  std::size_t index = 0;  ///< the stage's position in the scenario
  /// The hole of the last drill stage before it (a breakout stage's default radius).
  std::optional<double> drilled_radius;
};

/// Reads the stage's keys from `cfg` (the stage's own table; `type` and `name` are read by
/// make_stage) and returns the stage. Throws InputError naming the key.
using StageFactory = std::unique_ptr<Stage> (*)(Config& cfg, const StageSetting& setting);

std::unique_ptr<Stage> make_pack_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_expand_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_bond_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_cycle_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_move_wall_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_strain_cell_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_servo_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_remove_floaters_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_friction_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_save_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_drill_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_measure_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_bond_strength_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_figure_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_breakout_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_vtk_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_forces_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_crushing_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_crushing_onset_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_triaxial_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_place_stage(Config& cfg, const StageSetting& setting);
std::unique_ptr<Stage> make_prescribe_stage(Config& cfg, const StageSetting& setting);

/// Builds a stage from its table: its `type` from the registry, then its `name` (default
/// "<type>-<index>").
std::unique_ptr<Stage> make_stage(Config& cfg, const StageSetting& setting);

}  // namespace dembreak
