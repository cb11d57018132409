#pragma once
// The numeric parameters of the servo stages, described once (io/ParameterTable.h): the servo
// gains and ramp (the defaults of the walls' ServoControl, docs/model.md §4.4), the equilibrium
// criteria of the stages that cycle to one (§5.5), and a servo target; and where the other
// stages' descriptions are read for the scenario reference.
#include <array>
#include <vector>

#include "io/ParameterTable.h"
#include "stage/StageSupport.h"
#include "wall/Servo.h"

namespace dembreak {

inline constexpr std::array<Parameter<ServoControl>, 4> servo_parameters{{
    {count_parameter("ramp_cycles", Range::closed(0.0, 1099511627776.0), Range::closed(0.0, 1e8),
                     "σ_req ramps linearly from the wall's current target or stress over this many cycles"),
     &ServoControl::ramp_cycles},
    {number_parameter("relaxation", {0.0, 1.0, true, false}, Range::closed(0.01, 1.0),
                      "α of the gain G = α A_w/(K_w Δt)"),
     &ServoControl::relaxation},
    {number_parameter("max_step_fraction", {0.0, 0.5, true, false}, Range::closed(1e-6, 0.05),
                      "speed cap: v_max Δt ≤ this × R_min"),
     &ServoControl::max_step_fraction},
    {quantity_parameter("max_speed", Dimension::velocity, "m/s", Range::non_negative(), Range::closed(0.0, 10.0),
                        "explicit speed cap (0: from `max_step_fraction`)"),
     &ServoControl::max_speed},
}};

inline constexpr std::array<Parameter<EquilibriumCriteria>, 3> equilibrium_parameters{{
    {number_parameter("tolerance", {0.0, 1.0, true, false}, {0.0, 0.1, true, false},
                      "servo walls within this × σ_req of their targets"),
     &EquilibriumCriteria::tolerance},
    {number_parameter("until_ratio", Range::positive(), {0.0, 0.1, true, false},
                      "and R_unb below it (checked every 100 cycles)"),
     &EquilibriumCriteria::until_ratio},
    {default_from(count_parameter("max_cycles", Range::closed(1.0, 1099511627776.0), Range::closed(1.0, 1e9),
                                  "stops with the reached stresses and the cause after this many cycles"),
                  "200000 (`servo`: `ramp_cycles` + 200000)"),
     &EquilibriumCriteria::max_cycles},
}};

/// One entry of a servo stage's `targets` table: a wall's name or a group (all, x, y, z).
inline constexpr ParameterInfo servo_target_parameter =
    refused_as(required(quantity_parameter("targets.<wall or group>", Dimension::stress, "MPa", Range::non_negative(),
                                           Range::closed(1e3, 1e9), "σ_req of the wall or group, compression positive")),
               "is tensile: stresses are compression positive and a servo wall cannot pull; give a value >= 0");

/// The vertical axis of a hole (drill, breakout): a point [x, y, z] on it, z not used.
inline constexpr ParameterInfo vertical_axis_parameter =
    default_from(vector_parameter("axis", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                                  "a point [x, y, z] on the hole's vertical axis (z not used)"),
                 "midway between the lateral walls");

/// Appends the described parameters of the drill stage to the scenario reference (the table binds
/// to the stage's class, in stage/DrillStage.cpp).
void describe_drill_parameters(std::vector<DescribedParameter>& rows);
/// … of the expand stage.
void describe_expand_parameters(std::vector<DescribedParameter>& rows);
/// … of the remove_floaters stage (beside the equilibrium criteria it shares with servo).
void describe_remove_floaters_parameters(std::vector<DescribedParameter>& rows);
/// … of the other stages, each in its stage's file.
void describe_cycle_parameters(std::vector<DescribedParameter>& rows);
void describe_move_wall_parameters(std::vector<DescribedParameter>& rows);
void describe_strain_cell_parameters(std::vector<DescribedParameter>& rows);
void describe_friction_parameters(std::vector<DescribedParameter>& rows);
void describe_bond_strength_parameters(std::vector<DescribedParameter>& rows);
void describe_bond_distribution_parameters(std::vector<DescribedParameter>& rows);
void describe_crushing_onset_parameters(std::vector<DescribedParameter>& rows);
void describe_vtk_parameters(std::vector<DescribedParameter>& rows);
void describe_place_parameters(std::vector<DescribedParameter>& rows);
void describe_prescribe_parameters(std::vector<DescribedParameter>& rows);
void describe_pack_stage_parameters(std::vector<DescribedParameter>& rows);
void describe_breakout_stage_parameters(std::vector<DescribedParameter>& rows);
void describe_measure_parameters(std::vector<DescribedParameter>& rows);

}  // namespace dembreak
