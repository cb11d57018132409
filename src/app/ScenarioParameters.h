#pragma once
// The numeric parameters of a scenario's top level, [domain], [output], [integration]'s
// `gravity` and `timestep`, and of the [[walls]] tables, described once (io/ParameterTable.h):
// the defaults are Scenario's and Domain's initializers; the walls' differ by shape and are
// written in their descriptions.
#include <array>

#include "app/Scenario.h"
#include "core/Domain.h"
#include "integrate/Leapfrog.h"
#include "io/ParameterTable.h"
#include "wall/Wall.h"

namespace dembreak {

inline constexpr std::array<Parameter<Scenario>, 1> seed_parameters{{
    {count_parameter("seed", Range::non_negative(), {},
                     "seeds every random draw (packing, bond selection and strengths, crushing strengths)"),
     &Scenario::seed},
}};

inline constexpr std::array<Parameter<Domain>, 2> domain_parameters{{
    {vector_parameter("lo", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0), "the box's lower corner"),
     &Domain::lo},
    {required(vector_parameter("hi", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                               "its upper corner, above `lo` on every axis")),
     &Domain::hi},
}};

inline constexpr std::array<Parameter<Scenario>, 3> output_parameters{{
    {count_parameter("history_interval", Range::non_negative(), Range::closed(0.0, 1e7),
                     "steps between history rows (0 = none)"),
     &Scenario::history_interval},
    {count_parameter("checkpoint_interval", Range::non_negative(), Range::closed(0.0, 1e9),
                     "steps between automatic checkpoints (0 = none)"),
     &Scenario::checkpoint_interval},
    {count_parameter("vtk_interval", Range::non_negative(), Range::closed(0.0, 1e9),
                     "steps between VTK frames while the model cycles (0 = none)"),
     &Scenario::vtk_interval},
}};

inline constexpr std::array<Parameter<IntegrationSettings>, 1> gravity_parameters{{
    {vector_parameter("gravity", Dimension::acceleration, "m/s2", {}, Range::closed(-100.0, 100.0),
                      "g (the study uses none)"),
     &IntegrationSettings::gravity},
}};

/// `timestep`: "auto" (s Δt_crit, the default) or a time.
inline constexpr ParameterInfo timestep_parameter = default_from(
    quantity_parameter("timestep", Dimension::time, "s", Range::positive(), Range::closed(1e-12, 1e-2),
                       "a fixed Δt instead of s Δt_crit; refused above s Δt_crit (§3.4)"),
    "`\"auto\"`");

/// A [[walls]] table's numbers; the defaults are Wall's initializers (a plane's `point` and
/// `normal` have none).
inline constexpr std::array<Parameter<Wall>, 6> wall_parameters{{
    {default_from(vector_parameter("point", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                                   "plane: a point on it; cylinder: a point on the axis"),
                  "plane: required; cylinder: [0, 0, 0]"),
     &Wall::point},
    {default_from(vector_parameter("normal", Dimension::dimensionless, "", {}, Range::closed(-1e3, 1e3),
                                   "plane: its normal into the specimen (normalised)"),
                  "plane: required"),
     &Wall::normal},
    {vector_parameter("axis", Dimension::dimensionless, "", {}, Range::closed(-1e3, 1e3),
                      "cylinder: the axis direction (normalised), non-zero"),
     &Wall::normal},
    {required(quantity_parameter("radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-3, 10.0),
                                 "cylinder: R_w")),
     &Wall::radius},
    {quantity_parameter("velocity", Dimension::velocity, "m/s", {}, Range::closed(-10.0, 10.0),
                        "along the inward normal (positive moves into the specimen)"),
     &Wall::velocity},
    {number_parameter("friction", Range::non_negative(), Range::closed(0.0, 2.0),
                      "μ_w (a contact's μ is the smaller of the wall's and the ball's)"),
     &Wall::friction},
}};

/// A [[walls]] table's optional numbers (absent: unbounded, or the area from the geometry).
inline constexpr std::array<ParameterInfo, 3> wall_optional_parameters{{
    default_from(vector_parameter("half_extent", Dimension::length, "mm", Range::non_negative(),
                                  Range::closed(0.0, 10.0),
                                  "plane: half-extents of a bounded rectangle along its two tangents, the first two "
                                  "> 0 (the third is not used)"),
                 "unbounded"),
    default_from(quantity_parameter("half_length", Dimension::length, "mm", Range::positive(),
                                    Range::closed(1e-3, 10.0), "cylinder: half its length along the axis"),
                 "unbounded"),
    default_from(number_parameter("area", Range::positive(), Range::closed(1e-8, 100.0),
                                  "in m²: the area the wall stress divides by (§4.3)"),
                 "from the geometry"),
}};

}  // namespace dembreak
