#pragma once
// The [integration] and [neighbor] tables' numeric parameters, described once
// (io/ParameterTable.h): the defaults are IntegrationSettings' and NeighborSettings' initializers.
// IntegrationSettings lives in integrate/, beside io in the layering, so its description is here.
#include <array>

#include "engine/Simulation.h"
#include "integrate/Leapfrog.h"
#include "io/ParameterTable.h"

namespace dembreak {

inline constexpr std::array<Parameter<IntegrationSettings>, 4> integration_parameters{{
    {number_parameter("local_damping", {0.0, 1.0, false, true}, Range::closed(0.0, 0.9),
                      "α of local non-viscous damping (§3.2)"),
     &IntegrationSettings::local_damping},
    {number_parameter("safety_factor", {0.0, 1.0, true, false}, Range::closed(0.05, 1.0),
                      "s: Δt = s Δt_crit, and a given `timestep` above s Δt_crit is refused (§3.4)"),
     &IntegrationSettings::safety_factor},
    {number_parameter("density_scale", Range::positive(), Range::closed(1e-3, 1e6),
                      "uniform inertial density factor (§3.5)"),
     &IntegrationSettings::density_scale},
    {count_parameter("timestep_interval", Range::closed(1.0, 1e6), Range::closed(1.0, 1e5),
                     "cycles between Δt_crit estimates"),
     &IntegrationSettings::timestep_interval},
}};

inline constexpr std::array<Parameter<NeighborSettings>, 2> neighbor_parameters{{
    {default_from(quantity_parameter("skin", Dimension::length, "mm", Range::non_negative(), Range::closed(0.0, 0.01),
                                     "Verlet skin of the candidate pairs"),
                  "0 = 0.5 R_min"),
     &NeighborSettings::skin},
    {count_parameter("sort_interval", Range::non_negative(), Range::closed(0.0, 1e7),
                     "steps between Morton re-sorts (0 = never)"),
     &NeighborSettings::sort_interval},
}};

}  // namespace dembreak
