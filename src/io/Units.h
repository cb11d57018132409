#pragma once
// Quantities with units in scenario values: "50 MPa", "1.25 cm", "2650 kg/m3". Plain numbers
// are SI. A unit must belong to the dimension the key expects.
#include <optional>
#include <string>
#include <string_view>

namespace dembreak {

enum class Dimension {
  dimensionless,
  length,
  stress,
  force,
  time,
  velocity,
  acceleration,
  density,
  stiffness,  ///< N/m
  rate,       ///< 1/s
  angle,      ///< degrees internally for angles given by users
  mass,
};

std::string_view dimension_name(Dimension d);

/// Parses "value unit"; returns the SI value, or nullopt with `error` set.
std::optional<double> parse_quantity(std::string_view text, Dimension expected, std::string& error);

}  // namespace dembreak
