#pragma once
// One description per settings struct: each scenario parameter's TOML key, unit, hard range
// (refused), plausible range (warned), and meaning, bound to the struct member that holds it.
// The default is that member's initializer, read from a value-initialised struct, so a default
// is written once, in the struct, and the parser (io/ParameterReader.h), the range checks and
// the scenario reference of docs/user-guide.md (`dembreak describe-parameters`) all take it
// from there. Plain constexpr data without TOML: the physics folders declare their tables
// beside their settings.
#include <fmt/format.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/Vec3.h"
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
  int components = 1;  ///< 3: an [x, y, z] array; 0: a list; each component or element in the ranges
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
/// An [x, y, z] array of quantities, each component checked against the ranges.
constexpr ParameterInfo vector_parameter(std::string_view key, Dimension dim, std::string_view unit, Range hard,
                                         Range plausible, std::string_view meaning) {
  ParameterInfo p{key, dim, unit, hard, plausible, meaning, false, {}, false, {}};
  p.components = 3;
  return p;
}
/// A non-empty list of quantities, each element checked against the ranges.
constexpr ParameterInfo list_parameter(std::string_view key, Dimension dim, std::string_view unit, Range hard,
                                       Range plausible, std::string_view meaning) {
  ParameterInfo p{key, dim, unit, hard, plausible, meaning, false, {}, false, {}};
  p.components = 0;
  return p;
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
  std::uint32_t S::*count32 = nullptr;
  Vec3 S::*vector = nullptr;

  constexpr Parameter(ParameterInfo i, double S::*m) : info(i), real(m) {}
  constexpr Parameter(ParameterInfo i, Vec3 S::*m) : info(i), vector(m) {}
  constexpr Parameter(ParameterInfo i, std::uint64_t S::*m) : info(i), count(m) {}
  constexpr Parameter(ParameterInfo i, int S::*m) : info(i), small_count(m) {}
  constexpr Parameter(ParameterInfo i, std::uint32_t S::*m) : info(i), count32(m) {}

  /// The member's initializer: the default.
  double fallback() const {
    static const S defaults{};
    if (vector) return 0.0;
    if (real) return defaults.*real;
    if (count) return static_cast<double>(defaults.*count);
    if (count32) return static_cast<double>(defaults.*count32);
    return static_cast<double>(defaults.*small_count);
  }
  /// The member's initializer of a vector parameter.
  Vec3 fallback_vector() const {
    static const S defaults{};
    if (!vector) return {};
    // GCC 12 reads the null member pointer's offset (−1) into `defaults` on paths the test above
    // rules out and reports -Warray-bounds; the read happens only for a non-null pointer.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
    return defaults.*vector;
#pragma GCC diagnostic pop
  }
  /// The member's value in `s` (0 for a vector parameter).
  double value(const S& s) const {
    if (vector) return 0.0;
    if (real) return s.*real;
    if (count) return static_cast<double>(s.*count);
    if (count32) return static_cast<double>(s.*count32);
    return static_cast<double>(s.*small_count);
  }
  void assign(S& s, double v) const {
    if (real)
      s.*real = v;
    else if (count)
      s.*count = static_cast<std::uint64_t>(v);
    else if (count32)
      s.*count32 = static_cast<std::uint32_t>(v);
    else
      s.*small_count = static_cast<int>(v);
  }
};

/// One row of the scenario reference: where the parameter lives and its description.
struct DescribedParameter {
  std::string table;  ///< where it is given, as markdown: "`[crushing]`", "`breakout`"
  ParameterInfo info;
  double fallback = 0.0;
  std::optional<Vec3> vector_fallback;  ///< the default of an [x, y, z] parameter
};

template <class S, std::size_t N>
void describe_parameters(std::vector<DescribedParameter>& out, std::string_view table,
                         const std::array<Parameter<S>, N>& parameters) {
  for (const Parameter<S>& p : parameters)
    out.push_back({std::string(table), p.info, p.fallback(),
                   p.info.components == 3 ? std::optional<Vec3>(p.fallback_vector()) : std::nullopt});
}

/// Appends parameters that no settings member holds (an optional key, a key of a nested table):
/// each default is its description's `default_text`, or `required`.
template <std::size_t N>
void describe_parameters(std::vector<DescribedParameter>& out, std::string_view table,
                         const std::array<ParameterInfo, N>& parameters) {
  for (const ParameterInfo& p : parameters) out.push_back({std::string(table), p, 0.0, std::nullopt});
}

/// The first scalar parameter of `parameters` whose value in `s` lies outside its hard range, as
/// "TABLE KEY = VALUE UNIT is outside its allowed range RANGE", or none: a model read back (a
/// checkpoint) holds only values its scenario could have given.
template <class S, std::size_t N>
std::optional<std::string> value_outside_hard_range(std::string_view table, const std::array<Parameter<S>, N>& parameters,
                                                    const S& s) {
  for (const Parameter<S>& p : parameters) {
    if (p.vector) continue;
    const double v = p.value(s);
    if (!p.info.hard.contains(v))
      return fmt::format("{} {} = {} {} is outside its allowed range {}", table, p.info.key, v,
                         internal_unit(p.info.dimension), p.info.hard.describe());
  }
  return std::nullopt;
}

/// The scenario reference of `rows` as a markdown table: key, unit, default, refused, warned
/// outside, meaning.
std::string parameters_markdown(const std::vector<DescribedParameter>& rows);

}  // namespace dembreak
