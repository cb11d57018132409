#pragma once
// The [material] table's numeric parameters, described once (io/ParameterTable.h): the contact
// law's keys (docs/model.md §1) and the balls' density and friction. The scenario copies them
// into the model's ContactLaw and the stages' MaterialDefaults.
#include <array>

#include "io/ParameterTable.h"

namespace dembreak {

struct MaterialSettings {
  double density = 2650.0;        ///< ball density [kg/m³]
  double shear_modulus = 0.0;     ///< hertz_mindlin: G of the grains [Pa] (required)
  double poisson_ratio = 0.0;     ///< hertz_mindlin: ν of the grains (required)
  double timestep_overlap = 0.05;  ///< hertz_mindlin: U_ref/R of the Δt_crit rating of a free ball
  double kn = 0.0;                ///< constant convention: K_n [N/m] (required)
  double ks = 0.0;                ///< constant convention: K_s [N/m] (default kn/5)
  double contact_modulus = 0.0;   ///< pfc4/pfc5: E_c or E* [Pa] (required)
  double kn_over_ks = 5.0;        ///< pfc4/pfc5: K_n/K_s
  double friction = 0.0;          ///< ball μ
  double wall_friction = 0.0;     ///< wall μ
};

inline constexpr std::array<Parameter<MaterialSettings>, 10> material_parameters{{
    {quantity_parameter("density", Dimension::density, "kg/m3", Range::positive(), Range::closed(500.0, 20000.0),
                        "ball density"),
     &MaterialSettings::density},
    {required(quantity_parameter("shear_modulus", Dimension::stress, "GPa", Range::positive(),
                                 Range::closed(1e7, 1e12), "`hertz_mindlin`: G of the grains (§1.4)")),
     &MaterialSettings::shear_modulus},
    {required(number_parameter("poisson_ratio", {0.0, 0.5, false, true}, Range::closed(0.0, 0.49),
                               "`hertz_mindlin`: ν of the grains; 0.5 would make K_n infinite")),
     &MaterialSettings::poisson_ratio},
    {number_parameter("timestep_overlap", {0.0, 0.5, true, false}, Range::closed(1e-3, 0.2),
                      "`hertz_mindlin`: U_ref/R at which a ball without contacts is rated in Δt_crit"),
     &MaterialSettings::timestep_overlap},
    {required(quantity_parameter("kn", Dimension::stiffness, "N/m", Range::positive(), Range::closed(1e2, 1e13),
                                 "`constant` convention: K_n")),
     &MaterialSettings::kn},
    {default_from(quantity_parameter("ks", Dimension::stiffness, "N/m", Range::non_negative(),
                                     Range::closed(0.0, 1e13), "`constant` convention: K_s"),
                  "kn/5"),
     &MaterialSettings::ks},
    {required(quantity_parameter("contact_modulus", Dimension::stress, "GPa", Range::positive(),
                                 Range::closed(1e7, 1e12), "`pfc4`/`pfc5` convention: E_c or E* (§1.2)")),
     &MaterialSettings::contact_modulus},
    {number_parameter("kn_over_ks", Range::positive(), Range::closed(0.1, 20.0),
                      "`pfc4`/`pfc5`: K_n/K_s (Table 1 prints 0.2; see docs/model.md §2.6)"),
     &MaterialSettings::kn_over_ks},
    {number_parameter("friction", Range::non_negative(), Range::closed(0.0, 2.0),
                      "ball μ (a contact's μ is the smaller of its two balls')"),
     &MaterialSettings::friction},
    {number_parameter("wall_friction", Range::non_negative(), Range::closed(0.0, 2.0), "the walls' μ"),
     &MaterialSettings::wall_friction},
}};

}  // namespace dembreak
