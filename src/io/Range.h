#pragma once
// An interval of allowed values, open or closed at each end; plain constexpr data, so the
// parameter descriptions beside the physics' settings structs (io/ParameterTable.h) can hold it.
#include <limits>
#include <string>
#include <string_view>

namespace dembreak {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static constexpr Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static constexpr Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr Range closed(double a, double b) { return {a, b, false, false}; }
  static constexpr Range at_least(double a) { return {a, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr Range at_most(double b) { return {-std::numeric_limits<double>::infinity(), b, false, false}; }
  constexpr bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "[0, 1)", "> 0", "any value"; values divided by `scale` and followed by `unit` when given.
  std::string describe(double scale = 1.0, std::string_view unit = {}) const;
};

}  // namespace dembreak
