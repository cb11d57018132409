#pragma once
// One description per settings struct: each scenario parameter's TOML key, unit, hard range
// (refused), plausible range (warned), and meaning, bound to the struct member that holds it.
// The default is that member's initializer, read from a value-initialised struct, so a default
// is written once, in the struct, and the parser (io/ParameterReader.h), the range checks and
// the scenario reference of docs/user-guide.md (`dembreak describe-parameters`) all take it
// from there. Plain constexpr data without TOML: the physics folders declare their tables
// beside their settings.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/Range.h"
#include "io/Units.h"

namespace dembreak {

/// What reading and documenting one parameter needs, whatever struct holds it.
struct ParameterInfo {
  std::string_view key;
  Dimension dimension = Dimension::dimensionless;
  std::string_view unit;  ///< the unit the reference and the hints speak in ("MPa", "mm"); "" = internal
  Range hard;             ///< refused outside (Config's "value … is out of range")
  Range plausible;        ///< runs outside, with an input warning
  std::string_view meaning;
  bool required = false;          ///< no default: the key must be given
  std::string_view default_text;  ///< the default when it is not the member's value (e.g. "kn/5")
  bool integer = false;           ///< a count (read with Config::integer)
  /// Why a value outside `hard` is refused, after "VALUE UNIT " (e.g. "is tensile: …"); empty:
  /// Config's "value … is out of range: allowed …".
  std::string_view refusal;
};

constexpr ParameterInfo quantity_parameter(std::string_view key, Dimension dim, std::string_view unit, Range hard,
                                           Range plausible, std::string_view meaning) {
  return {key, dim, unit, hard, plausible, meaning, false, {}, false, {}};
}
constexpr ParameterInfo number_parameter(std::string_view key, Range hard, Range plausible, std::string_view meaning) {
  return {key, Dimension::dimensionless, {}, hard, plausible, meaning, false, {}, false, {}};
}
constexpr ParameterInfo count_parameter(std::string_view key, Range hard, Range plausible, std::string_view meaning) {
  return {key, Dimension::dimensionless, {}, hard, plausible, meaning, false, {}, true, {}};
}
/// The same parameter without a default (the key must be given).
constexpr ParameterInfo required(ParameterInfo p) {
  p.required = true;
  return p;
}
/// The same parameter with a default that another value sets (shown as `text`).
constexpr ParameterInfo default_from(ParameterInfo p, std::string_view text) {
  p.default_text = text;
  return p;
}

/// The same parameter refused outside its hard range with `why` (see ParameterInfo::refusal).
constexpr ParameterInfo refused_as(ParameterInfo p, std::string_view why) {
  p.refusal = why;
  return p;
}

/// One parameter of the settings struct S: its description and the member that holds it (a
/// real number, or a count).
template <class S>
struct Parameter {
  ParameterInfo info;
  double S::*real = nullptr;
  std::uint64_t S::*count = nullptr;
  int S::*small_count = nullptr;

  constexpr Parameter(ParameterInfo i, double S::*m) : info(i), real(m) {}
  constexpr Parameter(ParameterInfo i, std::uint64_t S::*m) : info(i), count(m) {}
  constexpr Parameter(ParameterInfo i, int S::*m) : info(i), small_count(m) {}

  /// The member's initializer: the default.
  double fallback() const {
    static const S defaults{};
    if (real) return defaults.*real;
    if (count) return static_cast<double>(defaults.*count);
    return static_cast<double>(defaults.*small_count);
  }
  void assign(S& s, double v) const {
    if (real)
      s.*real = v;
    else if (count)
      s.*count = static_cast<std::uint64_t>(v);
    else
      s.*small_count = static_cast<int>(v);
  }
};

/// One row of the scenario reference: where the parameter lives and its description.
struct DescribedParameter {
  std::string table;  ///< where it is given, as markdown: "`[crushing]`", "`breakout`"
  ParameterInfo info;
  double fallback = 0.0;
};

template <class S, std::size_t N>
void describe_parameters(std::vector<DescribedParameter>& out, std::string_view table,
                         const std::array<Parameter<S>, N>& parameters) {
  for (const Parameter<S>& p : parameters) out.push_back({std::string(table), p.info, p.fallback()});
}

/// The scenario reference of `rows` as a markdown table: key, unit, default, refused, warned
/// outside, meaning.
std::string parameters_markdown(const std::vector<DescribedParameter>& rows);

}  // namespace dembreak
