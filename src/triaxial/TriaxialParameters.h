#pragma once
// The numeric parameters of the `triaxial` stage, described once (io/ParameterTable.h): the
// defaults are TriaxialSettings' initializers.
#include <array>

#include "io/ParameterTable.h"
#include "triaxial/TriaxialTest.h"

namespace dembreak {

/// The stage's confining stresses, one test each (TriaxialSettings holds one test's σ3).
inline constexpr ParameterInfo confining_stresses_parameter =
    required(list_parameter("confining_stresses", Dimension::stress, "MPa", {}, Range::closed(0.0, 1e9),
                            "σ3 of each test, compression positive, each once (0: unconfined)"));

inline constexpr std::array<Parameter<TriaxialSettings>, 11> triaxial_parameters{{
    {required(quantity_parameter("strain_rate", Dimension::rate, "1/s", Range::positive(), Range::closed(1e-3, 100.0),
                                 "ε̇_a: each platen moves at ε̇_a H0/2")),
     &TriaxialSettings::axial_strain_rate},
    {number_parameter("max_axial_strain", {0.0, 0.5, true, false}, Range::closed(1e-4, 0.2),
                      "the loading stops at this axial strain …"),
     &TriaxialSettings::max_axial_strain},
    {number_parameter("post_peak_drop", {0.0, 1.0, false, true}, Range::closed(0.0, 0.9),
                      "… or once q has fallen this fraction below a peak that rose more than max(σ3, starting "
                      "stress) (0 = off)"),
     &TriaxialSettings::post_peak_drop},
    {count_parameter("sample_interval", Range::closed(1.0, 1e6), Range::closed(1.0, 1e5), "cycles between curve points"),
     &TriaxialSettings::sample_interval},
    {count_parameter("ramp_cycles", Range::closed(0.0, 1099511627776.0), Range::closed(0.0, 1e8),
                     "isotropic phase: the six walls ramp to σ3 over this many cycles"),
     &TriaxialSettings::ramp_cycles},
    {number_parameter("tolerance", {0.0, 1.0, true, false}, {0.0, 0.1, true, false},
                      "isotropic phase: every wall within this × max(σ3, starting stress) …"),
     &TriaxialSettings::tolerance},
    {number_parameter("until_ratio", Range::positive(), {0.0, 0.1, true, false}, "… and R_unb below it"),
     &TriaxialSettings::until_ratio},
    {default_from(count_parameter("isotropic_max_cycles", Range::closed(100.0, 1099511627776.0),
                                  Range::closed(100.0, 1e9), "the isotropic phase's cycle limit"),
                  "`ramp_cycles` + 200000"),
     &TriaxialSettings::isotropic_max_cycles},
    {count_parameter("max_cycles", Range::closed(100.0, 1099511627776.0), Range::closed(100.0, 1e10),
                     "the loading's cycle limit"),
     &TriaxialSettings::loading_max_cycles},
    {number_parameter("relaxation", {0.0, 1.0, true, false}, Range::closed(0.01, 1.0), "servo gain α (§4.4)"),
     &TriaxialSettings::relaxation},
    {number_parameter("servo_speed_factor", Range::positive(), Range::closed(1.0, 1000.0),
                      "servo speeds capped at this × the platen speed, in both phases"),
     &TriaxialSettings::servo_speed_factor},
}};

}  // namespace dembreak
