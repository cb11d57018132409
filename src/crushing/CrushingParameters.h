#pragma once
// The [crushing] table's numeric parameters (docs/model.md §6), described once: the defaults
// are CrushingSettings' initializers (io/ParameterTable.h).
#include <array>
#include <cstdint>

#include "crushing/CrushingModel.h"
#include "io/ParameterTable.h"

namespace dembreak {

inline constexpr std::array<Parameter<CrushingSettings>, 13> crushing_parameters{{
    {quantity_parameter("mean_strength", Dimension::stress, "MPa", Range::positive(), Range::closed(1e6, 2e9),
                        "mean σ_crush (§6.2)"),
     &CrushingSettings::mean_strength},
    {number_parameter("weibull_modulus", Range::positive(), Range::closed(1.0, 20.0),
                      "Weibull m; σ_0 = mean/Γ(1 + 1/m)"),
     &CrushingSettings::weibull_modulus},
    {quantity_parameter("strength_sd", Dimension::stress, "MPa", Range::non_negative(), Range::closed(1e4, 2e9),
                        "`normal` only: standard deviation of σ_crush"),
     &CrushingSettings::strength_sd},
    {quantity_parameter("strength_min", Dimension::stress, "MPa", Range::non_negative(), Range::closed(0.0, 2e9),
                        "`normal` only: truncation point, below `mean_strength`"),
     &CrushingSettings::strength_min},
    {quantity_parameter("reference_diameter", Dimension::length, "mm", Range::positive(), Range::closed(1e-5, 0.1),
                        "`weibull` with `size_effect` only: D_ref of σ_0 ∝ (D/D_ref)^(−3/m)"),
     &CrushingSettings::reference_diameter},
    {number_parameter("crushed_stiffness_factor", {0.0, 1.0, true, false}, Range::closed(0.01, 1.0),
                      "f_p set when the grain crushes (§6.3): its springs (ball–ball in series, its wall contacts "
                      "directly) scale by it, stored shear forces are kept"),
     &CrushingSettings::crushed_stiffness_factor},
    {number_parameter("crushed_radius_factor", {0.0, 1.0, true, false}, Range::closed(0.5, 1.0),
                      "a crushed grain's contact radius over its radius (1: the study's model); below 1 its fragments "
                      "repack into the pores, an inelastic compaction (Li et al. 2006); solid radius, mass, bonds and "
                      "porosity stay. Not in the study"),
     &CrushingSettings::crushed_radius_factor},
    {number_parameter("recovery_porosity_drop", {0.0, 1.0, true, false}, {0.0, 0.2, true, false},
                      "Δφ_rec of the `relative` recovery (§6.4): φ_min = φ_c − Δφ_rec"),
     &CrushingSettings::recovery_porosity_drop},
    {number_parameter("recovery_porosity_initial", {0.0, 1.0, true, true}, Range::closed(0.05, 0.7),
                      "φ0 of the `absolute` recovery (§6.4)"),
     &CrushingSettings::recovery_porosity_initial},
    {number_parameter("recovery_porosity_min", {0.0, 1.0, false, true}, Range::closed(0.01, 0.7),
                      "φ_min of the `absolute` recovery, below `recovery_porosity_initial`"),
     &CrushingSettings::recovery_porosity_min},
    {quantity_parameter("local_porosity_radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 0.1),
                        "φ_loc: porosity of the vertical column of this radius about the grain, platen to platen, by "
                        "the column partition of §7.3 (also φ_c, at crushing)"),
     &CrushingSettings::local_porosity_radius},
    {quantity_parameter("lattice_spacing", Dimension::length, "mm", Range::positive(), Range::closed(1e-6, 1e-2),
                        "δ of that partition; at least `local_porosity_radius`/1000"),
     &CrushingSettings::lattice_spacing},
    {count_parameter("check_interval", Range::closed(1.0, 1099511627776.0), Range::closed(1.0, 1e7),
                     "steps between recoveries (the crushing test itself runs every step)"),
     &CrushingSettings::check_interval},
}};

}  // namespace dembreak
