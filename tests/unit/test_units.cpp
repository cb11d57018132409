// parse_quantity: every unit of every dimension, plain numbers, spacing, and the errors for
// unknown units, units of the wrong dimension and text that is not a number.
//
// Suite names start with "unit" so that `ctest -R unit` selects them (gtest_discover_tests
// names tests Suite.Test without a prefix).
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "io/Units.h"

using dembreak::Dimension;
using dembreak::dimension_name;
using dembreak::parse_quantity;

namespace {

struct Case {
  const char* text;
  Dimension dim;
  double si;
};

std::optional<double> parse(std::string_view text, Dimension dim, std::string* error = nullptr) {
  std::string err;
  auto v = parse_quantity(text, dim, err);
  if (error) *error = err;
  return v;
}

std::string error_of(std::string_view text, Dimension dim) {
  std::string err;
  const auto v = parse_quantity(text, dim, err);
  EXPECT_FALSE(v.has_value()) << "'" << text << "' parsed as " << v.value_or(0.0);
  EXPECT_FALSE(err.empty()) << "no error text for '" << text << "'";
  return err;
}

void expect_contains(const std::string& text, std::string_view part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' does not contain '" << part << "'";
}

// Relative comparison: exact for factors of 1, a few ulps for scaled values.
void expect_si(const Case& c) {
  std::string err;
  const auto v = parse_quantity(c.text, c.dim, err);
  ASSERT_TRUE(v.has_value()) << "'" << c.text << "' (" << dimension_name(c.dim) << "): " << err;
  EXPECT_NEAR(*v, c.si, 1e-12 * std::abs(c.si)) << "'" << c.text << "'";
}

}  // namespace

TEST(unitUnits, Length) {
  for (const Case& c : std::vector<Case>{{"2 m", Dimension::length, 2.0},
                                         {"1.25 cm", Dimension::length, 0.0125},
                                         {"0.4 mm", Dimension::length, 4e-4},
                                         {"50 um", Dimension::length, 5e-5},
                                         {"50 µm", Dimension::length, 5e-5},
                                         {"3 km", Dimension::length, 3000.0}})
    expect_si(c);
}

TEST(unitUnits, Stress) {
  for (const Case& c : std::vector<Case>{{"12 Pa", Dimension::stress, 12.0},
                                         {"100 kPa", Dimension::stress, 1e5},
                                         {"50 MPa", Dimension::stress, 5e7},
                                         {"7 GPa", Dimension::stress, 7e9}})
    expect_si(c);
}

TEST(unitUnits, Force) {
  for (const Case& c : std::vector<Case>{{"3 N", Dimension::force, 3.0},
                                         {"2.5 kN", Dimension::force, 2500.0},
                                         {"1 MN", Dimension::force, 1e6}})
    expect_si(c);
}

TEST(unitUnits, Time) {
  for (const Case& c : std::vector<Case>{{"2 s", Dimension::time, 2.0},
                                         {"1 ms", Dimension::time, 1e-3},
                                         {"5 us", Dimension::time, 5e-6},
                                         {"5 µs", Dimension::time, 5e-6},
                                         {"20 ns", Dimension::time, 2e-8}})
    expect_si(c);
}

TEST(unitUnits, Velocity) {
  for (const Case& c : std::vector<Case>{{"0.05 m/s", Dimension::velocity, 0.05},
                                         {"5 cm/s", Dimension::velocity, 0.05},
                                         {"5 mm/s", Dimension::velocity, 5e-3},
                                         {"5 um/s", Dimension::velocity, 5e-6}})
    expect_si(c);
}

TEST(unitUnits, Acceleration) {
  for (const Case& c : std::vector<Case>{{"-9.81 m/s2", Dimension::acceleration, -9.81},
                                         {"9.81 m/s^2", Dimension::acceleration, 9.81}})
    expect_si(c);
}

TEST(unitUnits, Density) {
  for (const Case& c : std::vector<Case>{{"2650 kg/m3", Dimension::density, 2650.0},
                                         {"2650 kg/m^3", Dimension::density, 2650.0},
                                         {"2.65 g/cm3", Dimension::density, 2650.0},
                                         {"2.65 g/cm^3", Dimension::density, 2650.0}})
    expect_si(c);
}

TEST(unitUnits, Stiffness) {
  for (const Case& c : std::vector<Case>{{"5 N/m", Dimension::stiffness, 5.0},
                                         {"5 kN/m", Dimension::stiffness, 5e3},
                                         {"5 MN/m", Dimension::stiffness, 5e6},
                                         {"5 GN/m", Dimension::stiffness, 5e9}})
    expect_si(c);
}

TEST(unitUnits, Rate) {
  for (const Case& c : std::vector<Case>{{"20 1/s", Dimension::rate, 20.0},
                                         {"20 /s", Dimension::rate, 20.0},
                                         {"30 1/min", Dimension::rate, 0.5},
                                         {"12.5 rad/s", Dimension::rate, 12.5}})
    expect_si(c);
}

TEST(unitUnits, AnglesAreKeptInDegrees) {
  expect_si({"30 deg", Dimension::angle, 30.0});
  expect_si({"1 rad", Dimension::angle, 180.0 / std::numbers::pi});
  expect_si({"3.141592653589793 rad", Dimension::angle, 180.0});
}

TEST(unitUnits, Mass) {
  expect_si({"2 kg", Dimension::mass, 2.0});
  expect_si({"250 g", Dimension::mass, 0.25});
}

TEST(unitUnits, PercentIsDimensionless) {
  expect_si({"40 %", Dimension::dimensionless, 0.4});
  expect_si({"40%", Dimension::dimensionless, 0.4});
  EXPECT_FALSE(parse("40 %", Dimension::length).has_value());
}

TEST(unitUnits, PlainNumbersAreSI) {
  for (Dimension d : {Dimension::dimensionless, Dimension::length, Dimension::stress, Dimension::force,
                      Dimension::time, Dimension::velocity, Dimension::acceleration, Dimension::density,
                      Dimension::stiffness, Dimension::rate, Dimension::angle, Dimension::mass}) {
    const auto v = parse("0.125", d);
    ASSERT_TRUE(v.has_value()) << dimension_name(d);
    EXPECT_EQ(*v, 0.125);
  }
  EXPECT_EQ(parse("-3", Dimension::length), -3.0);
  EXPECT_EQ(parse("1e-3", Dimension::time), 1e-3);
}

TEST(unitUnits, SpacingAndNumberForms) {
  expect_si({"1.25cm", Dimension::length, 0.0125});
  expect_si({"  50   MPa  ", Dimension::stress, 5e7});
  expect_si({"\t7 GPa\n", Dimension::stress, 7e9});
  expect_si({"1e-3 m", Dimension::length, 1e-3});
  expect_si({"2.5E2 kPa", Dimension::stress, 2.5e5});
  expect_si({"-5 mm", Dimension::length, -5e-3});
  expect_si({".5 mm", Dimension::length, 5e-4});
}

TEST(unitUnits, UnitOfAnotherDimension) {
  std::string err = error_of("50 MPa", Dimension::length);
  expect_contains(err, "'MPa'");
  expect_contains(err, "length");
  err = error_of("7 mm", Dimension::stress);
  expect_contains(err, "'mm'");
  expect_contains(err, "stress");
  // Symbols shared between dimensions: "m" is a length, "m/s" a velocity, "s" a time.
  error_of("5 m", Dimension::velocity);
  error_of("5 m/s", Dimension::length);
  error_of("5 s", Dimension::rate);
  error_of("5 1/s", Dimension::time);
  error_of("5 g", Dimension::density);
  error_of("5 N", Dimension::stiffness);
  error_of("5 deg", Dimension::dimensionless);
}

TEST(unitUnits, UnknownUnit) {
  std::string err = error_of("0.3 parsecs", Dimension::length);
  expect_contains(err, "unknown unit 'parsecs'");
  expect_contains(err, std::string(dimension_name(Dimension::length)));
  // Units are case-sensitive and whole: no prefixes of known units, no stray words.
  error_of("50 mpa", Dimension::stress);
  error_of("50 MPA", Dimension::stress);
  error_of("5 m m", Dimension::length);
  error_of("5 mm extra", Dimension::length);
  error_of("5 kg/m", Dimension::density);
}

TEST(unitUnits, NotANumber) {
  for (const char* text : {"", "   ", "MPa", "MPa 50", "abc", "fifty MPa", "- 5 mm"}) {
    const std::string err = error_of(text, Dimension::stress);
    expect_contains(err, "not a number");
  }
}

TEST(unitUnits, NonFiniteValuesAreRejected) {
  error_of("inf MPa", Dimension::stress);
  error_of("nan", Dimension::dimensionless);
  error_of("1e999 Pa", Dimension::stress);  // out of range for a double
}

TEST(unitUnits, DimensionNames) {
  for (Dimension d : {Dimension::dimensionless, Dimension::length, Dimension::stress, Dimension::force,
                      Dimension::time, Dimension::velocity, Dimension::acceleration, Dimension::density,
                      Dimension::stiffness, Dimension::rate, Dimension::angle, Dimension::mass}) {
    EXPECT_FALSE(dimension_name(d).empty());
    EXPECT_NE(dimension_name(d), "?");
  }
  EXPECT_EQ(dimension_name(Dimension::length).substr(0, 6), "length");
  EXPECT_EQ(dimension_name(Dimension::stress).substr(0, 6), "stress");
}
