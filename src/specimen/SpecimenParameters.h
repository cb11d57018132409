#pragma once
// The numeric parameters of the genesis stages `pack` and `bond` (docs/model.md §5.1), described
// once (io/ParameterTable.h): the defaults are PackSettings' and BondSettings' initializers.
#include <array>

#include "io/ParameterTable.h"
#include "specimen/BondInstaller.h"
#include "specimen/RandomPacking.h"

namespace dembreak {

inline constexpr std::array<Parameter<PackSettings>, 10> pack_parameters{{
    {default_from(vector_parameter("region_lo", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                                   "the box the balls are placed in: its lower corner …"),
                  "`[domain]` `lo`"),
     &PackSettings::lo},
    {default_from(vector_parameter("region_hi", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                                   "… and its upper one (`region = \"cylinder\"`: the wall's radius bounds it)"),
                  "`[domain]` `hi`"),
     &PackSettings::hi},
    {required(quantity_parameter("radius_min", Dimension::length, "mm", Range::positive(), Range::closed(1e-6, 0.1),
                                 "full-size radii uniform on [radius_min, radius_max) (or `size_distribution`)")),
     &PackSettings::radius_min},
    {required(quantity_parameter("radius_max", Dimension::length, "mm", Range::positive(), Range::closed(1e-6, 0.1),
                                 "… at least radius_min")),
     &PackSettings::radius_max},
    {number_parameter("radius_scale", {0.0, 1.0, true, false}, Range::closed(0.1, 1.0),
                      "insert at this fraction of full size (0.5: the study's half size)"),
     &PackSettings::radius_scale},
    {count_parameter("count", Range::closed(0.0, 1e8), Range::closed(0.0, 1e8), "number of balls; 0: from `target_porosity`"),
     &PackSettings::count},
    {default_from(number_parameter("target_porosity", {0.0, 1.0, false, true}, Range::closed(0.0, 0.7),
                                   "porosity n of the full-size balls in the region: N from Σ(4/3)πR³ = (1 − n)V; at "
                                   "least 0.26 (the densest packing) without `count`"),
                  "0.4 (0 with `count`)"),
     &PackSettings::target_porosity},
    {default_from(quantity_parameter("density", Dimension::density, "kg/m3", Range::positive(),
                                     Range::closed(500.0, 20000.0), "the balls' density"),
                  "`[material]` `density`"),
     &PackSettings::density},
    {default_from(number_parameter("friction", Range::non_negative(), Range::closed(0.0, 2.0), "the balls' μ"),
                  "`[material]` `friction`"),
     &PackSettings::friction},
    {count_parameter("max_attempts", Range::at_least(1.0), Range::closed(1.0, 1e7),
                     "insertion attempts per ball before giving up"),
     &PackSettings::max_attempts},
}};

inline constexpr std::array<Parameter<BondSettings>, 6> bond_parameters{{
    {number_parameter("fraction", Range::closed(0.0, 1.0), Range::closed(0.0, 1.0),
                      "of the eligible contacts (U_n ≥ 0), exactly round(f N)"),
     &BondSettings::fraction},
    {default_from(quantity_parameter("gap_tolerance", Dimension::length, "mm", {}, Range::at_most(1e-3),
                                     "≥ 0: bond every pair with a gap up to this instead of `fraction`"),
                  "none"),
     &BondSettings::gap_tolerance},
    {required(quantity_parameter("cement_modulus", Dimension::stress, "GPa", Range::positive(), Range::closed(1e7, 1e12),
                                 "Ē_c: k̄_n = Ē_c/(R_A + R_B) (§2.2)")),
     &BondSettings::cement_modulus},
    {number_parameter("pb_kn_over_ks", Range::positive(), Range::closed(0.1, 20.0), "κ̄ = k̄_n/k̄_s"),
     &BondSettings::kn_over_ks},
    {number_parameter("moment_factor", Range::closed(0.0, 1.0), Range::closed(0.0, 1.0),
                      "β: the share of the bending and twisting moments in σ̄, τ̄ (§2.4)"),
     &BondSettings::moment_factor},
    {quantity_parameter("friction_angle", Dimension::angle, "deg", {0.0, 90.0, false, true}, Range::closed(0.0, 60.0),
                        "φ̄ of the Coulomb shear strength c̄ + σ̄ tan φ̄"),
     &BondSettings::friction_angle_deg},
}};

/// The rows of a `size_distribution` table given inline.
inline constexpr std::array<ParameterInfo, 2> size_distribution_parameters{{
    required(list_parameter("diameters", Dimension::length, "mm", {}, Range::closed(1e-6, 0.2),
                            "the curve's diameters, positive and increasing …")),
    required(list_parameter("passing", Dimension::dimensionless, "", {}, Range::closed(0.0, 1.0),
                            "… and the cumulative fraction passing each, from 0 to 1, not decreasing")),
}};

}  // namespace dembreak
