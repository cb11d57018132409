#pragma once
// The numeric parameters of the `breakout` stage (the §9 table of docs/model.md), described once:
// the defaults are BreakoutParameters' initializers (io/ParameterTable.h).
#include <array>

#include "breakout/BreakoutAnalysis.h"
#include "io/ParameterTable.h"

namespace dembreak::breakout {

inline constexpr std::array<Parameter<BreakoutParameters>, 11> breakout_parameters{{
    {quantity_parameter("cell_size", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 0.05),
                        "h: the square cells of the porosity field, anchored on the hole axis"),
     &BreakoutParameters::cell_size},
    {quantity_parameter("smoothing_radius", Dimension::length, "mm", Range::non_negative(), Range::closed(0.0, 0.05),
                        "R_sm: φ_s of a cell averages the cells with centres within it"),
     &BreakoutParameters::smoothing_radius},
    {number_parameter("threshold", Range::positive(), {0.0, 0.2, true, false},
                      "Δφ_th: a cell is compacted when φ_s^P − φ_s^F ≥ Δφ_th (§9 step 2)"),
     &BreakoutParameters::threshold},
    {quantity_parameter("window", Dimension::angle, "deg", {0.0, 90.0, true, false}, Range::closed(5.0, 90.0),
                        "half-width of the window about ±σh in which a band is sought"),
     &BreakoutParameters::window_half_width_deg},
    {quantity_parameter("station_spacing", Dimension::length, "mm", Range::positive(), Range::closed(5e-5, 0.05),
                        "width stations every this along the band …"),
     &BreakoutParameters::station_spacing},
    {quantity_parameter("station_from_wall", Dimension::length, "mm", Range::non_negative(), Range::closed(0.0, 0.05),
                        "… from ρ = a + this …"),
     &BreakoutParameters::station_first_offset},
    {quantity_parameter("station_before_tip", Dimension::length, "mm", Range::non_negative(), Range::closed(0.0, 0.05),
                        "… to L_± − this"),
     &BreakoutParameters::station_last_offset},
    {quantity_parameter("arc_sampling", Dimension::length, "mm", Range::positive(), Range::closed(1e-6, 0.01),
                        "spacing of the samples along each station's arc"),
     &BreakoutParameters::arc_sampling},
    {quantity_parameter("bin_width", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 0.1),
                        "Δs: the bins of the broken-bond density along the band"),
     &BreakoutParameters::bin_width},
    {quantity_parameter("wall_touch", Dimension::length, "mm", Range::non_negative(), Range::closed(0.0, 0.05),
                        "a band touches the wall with a cell at ρ ≤ a + this"),
     &BreakoutParameters::wall_touch_distance},
    {quantity_parameter("lattice_spacing", Dimension::length, "mm", Range::positive(), Range::closed(1e-6, 0.01),
                        "δ of the column partition (§7.3); at least `cell_size`/1000 and at most `cell_size`/4"),
     &BreakoutParameters::lattice_spacing},
}};

}  // namespace dembreak::breakout
