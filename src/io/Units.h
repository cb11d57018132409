#pragma once
// Quantities with units in scenario values: "50 MPa", "1.25 cm", "2650 kg/m3". Plain numbers
// are SI. A unit must belong to the dimension the key expects.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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

/// The symbol of the unit a value of `d` is held in ("Pa", "m", "deg"; empty when dimensionless).
std::string_view internal_unit(Dimension d);

/// A unit of `d` and its factor to the internal unit.
struct UnitScale {
  std::string_view symbol;
  double factor;
};
/// The units of `d` the scenario accepts, in the order of the Units table.
std::vector<UnitScale> units_of(Dimension d);
/// The factor of `symbol` (a unit of `d`) to the internal unit; 1 for an empty symbol.
double unit_factor(std::string_view symbol, Dimension d);

/// Parses "value unit"; returns the SI value, or nullopt with `error` set. `bare_number`, when
/// given, is set to whether the text was a number without a unit (taken in SI).
std::optional<double> parse_quantity(std::string_view text, Dimension expected, std::string& error,
                                     bool* bare_number = nullptr);

}  // namespace dembreak
