// The stage types of a scenario by name, each with its factory: the one list of stage types (in
// the order an unknown type's message lists them).
#include "stage/StageRegistry.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <string_view>

namespace dembreak {

namespace {

struct StageType {
  std::string_view name;
  StageFactory make;
};

constexpr std::array<StageType, 22> stage_types{{
    {"pack", &make_pack_stage},
    {"expand", &make_expand_stage},
    {"bond", &make_bond_stage},
    {"cycle", &make_cycle_stage},
    {"move_wall", &make_move_wall_stage},
    {"strain_cell", &make_strain_cell_stage},
    {"servo", &make_servo_stage},
    {"remove_floaters", &make_remove_floaters_stage},
    {"friction", &make_friction_stage},
    {"save", &make_save_stage},
    {"drill", &make_drill_stage},
    {"measure", &make_measure_stage},
    {"bond_strength", &make_bond_strength_stage},
    {"figure", &make_figure_stage},
    {"breakout", &make_breakout_stage},
    {"vtk", &make_vtk_stage},
    {"forces", &make_forces_stage},
    {"crushing", &make_crushing_stage},
    {"crushing_onset", &make_crushing_onset_stage},
    {"triaxial", &make_triaxial_stage},
    {"place", &make_place_stage},
    {"prescribe", &make_prescribe_stage},
}};

constexpr std::array<std::string_view, stage_types.size()> stage_type_names = [] {
  std::array<std::string_view, stage_types.size()> names{};
  for (std::size_t k = 0; k < stage_types.size(); ++k) names[k] = stage_types[k].name;
  return names;
}();

}  // namespace

std::unique_ptr<Stage> make_stage(Config& cfg, const StageSetting& setting) {
  const std::string type = cfg.choice("type", std::nullopt, stage_type_names);
  // `choice` refused every type the table does not list.
  const auto entry =
      std::find_if(stage_types.begin(), stage_types.end(), [&](const StageType& t) { return t.name == type; });
  const bool named = cfg.has("name");
  const std::string name = cfg.string("name", fmt::format("{}-{}", type, setting.index));
  // Names address stages in --set (stages.NAME.key; a name of digits only would read as an index)
  // and name kept checkpoint files.
  if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                             "0123456789_-") != std::string::npos ||
      std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; }))
    cfg.fail("name", fmt::format("'{}': a stage name is letters, digits, '_' and '-', not only digits", name));
  // A named stage's errors and warnings name its keys as --set addresses them.
  if (named) cfg.address_as("stages." + name);
  std::unique_ptr<Stage> stage = entry->make(cfg, setting);
  stage->name = name;
  cfg.finish();
  return stage;
}

}  // namespace dembreak
