#include "io/Units.h"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dembreak {

namespace {
struct Unit {
  std::string_view symbol;
  Dimension dim;
  double factor;
};
constexpr double deg = 1.0;  // angles are kept in degrees
constexpr std::array<Unit, 41> units{{
    {"m", Dimension::length, 1.0},          {"cm", Dimension::length, 1e-2},
    {"mm", Dimension::length, 1e-3},        {"um", Dimension::length, 1e-6},
    {"µm", Dimension::length, 1e-6},        {"km", Dimension::length, 1e3},
    {"Pa", Dimension::stress, 1.0},         {"kPa", Dimension::stress, 1e3},
    {"MPa", Dimension::stress, 1e6},        {"GPa", Dimension::stress, 1e9},
    {"N", Dimension::force, 1.0},           {"kN", Dimension::force, 1e3},
    {"MN", Dimension::force, 1e6},          {"s", Dimension::time, 1.0},
    {"ms", Dimension::time, 1e-3},          {"us", Dimension::time, 1e-6},
    {"µs", Dimension::time, 1e-6},          {"ns", Dimension::time, 1e-9},
    {"m/s", Dimension::velocity, 1.0},      {"cm/s", Dimension::velocity, 1e-2},
    {"mm/s", Dimension::velocity, 1e-3},    {"um/s", Dimension::velocity, 1e-6},
    {"m/s2", Dimension::acceleration, 1.0}, {"m/s^2", Dimension::acceleration, 1.0},
    {"kg/m3", Dimension::density, 1.0},     {"kg/m^3", Dimension::density, 1.0},
    {"g/cm3", Dimension::density, 1e3},     {"g/cm^3", Dimension::density, 1e3},
    {"N/m", Dimension::stiffness, 1.0},     {"kN/m", Dimension::stiffness, 1e3},
    {"MN/m", Dimension::stiffness, 1e6},    {"GN/m", Dimension::stiffness, 1e9},
    {"1/s", Dimension::rate, 1.0},          {"/s", Dimension::rate, 1.0},
    {"deg", Dimension::angle, deg},         {"rad", Dimension::angle, 180.0 / std::numbers::pi},
    {"kg", Dimension::mass, 1.0},           {"g", Dimension::mass, 1e-3},
    {"%", Dimension::dimensionless, 1e-2},  {"1/min", Dimension::rate, 1.0 / 60.0},
    {"rad/s", Dimension::rate, 1.0},  // a spin: the radian is the unit of an angle in SI
}};
}  // namespace

std::string_view internal_unit(Dimension d) {
  switch (d) {
    case Dimension::dimensionless:
      return "";
    case Dimension::length:
      return "m";
    case Dimension::stress:
      return "Pa";
    case Dimension::force:
      return "N";
    case Dimension::time:
      return "s";
    case Dimension::velocity:
      return "m/s";
    case Dimension::acceleration:
      return "m/s2";
    case Dimension::density:
      return "kg/m3";
    case Dimension::stiffness:
      return "N/m";
    case Dimension::rate:
      return "1/s";
    case Dimension::angle:
      return "deg";
    case Dimension::mass:
      return "kg";
  }
  return "";
}

std::vector<UnitScale> units_of(Dimension d) {
  std::vector<UnitScale> out;
  for (const Unit& u : units)
    if (u.dim == d) out.push_back({u.symbol, u.factor});
  return out;
}

double unit_factor(std::string_view symbol, Dimension d) {
  if (symbol.empty()) return 1.0;
  for (const Unit& u : units)
    if (u.dim == d && u.symbol == symbol) return u.factor;
  throw std::logic_error(fmt::format("unit_factor: '{}' is not a unit of {}", symbol, dimension_name(d)));
}

std::string_view dimension_name(Dimension d) {
  switch (d) {
    case Dimension::dimensionless:
      return "dimensionless";
    case Dimension::length:
      return "length (m, cm, mm, um)";
    case Dimension::stress:
      return "stress (Pa, kPa, MPa, GPa)";
    case Dimension::force:
      return "force (N, kN, MN)";
    case Dimension::time:
      return "time (s, ms, us, ns)";
    case Dimension::velocity:
      return "velocity (m/s, cm/s, mm/s, um/s)";
    case Dimension::acceleration:
      return "acceleration (m/s2)";
    case Dimension::density:
      return "density (kg/m3, g/cm3)";
    case Dimension::stiffness:
      return "stiffness (N/m, kN/m, MN/m, GN/m)";
    case Dimension::rate:
      return "rate (1/s, rad/s)";
    case Dimension::angle:
      return "angle (deg, rad)";
    case Dimension::mass:
      return "mass (kg, g)";
  }
  return "?";
}

std::optional<double> parse_quantity(std::string_view text, Dimension expected, std::string& error,
                                     bool* bare_number) {
  auto trim = [](std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
  };
  text = trim(text);
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr == begin) {
    error = fmt::format("'{}' is not a number with a unit", text);
    return std::nullopt;
  }
  const std::string_view unit = trim(std::string_view(ptr, static_cast<std::size_t>(end - ptr)));
  if (!std::isfinite(value)) {
    error = "value is not finite";
    return std::nullopt;
  }
  if (bare_number) *bare_number = unit.empty();
  if (unit.empty()) return value;
  for (const Unit& u : units) {
    if (u.symbol != unit) continue;
    if (u.dim != expected) {
      error = fmt::format("unit '{}' is not a {}", unit, dimension_name(expected));
      return std::nullopt;
    }
    return value * u.factor;
  }
  error = fmt::format("unknown unit '{}'; expected a {}", unit, dimension_name(expected));
  return std::nullopt;
}

}  // namespace dembreak
