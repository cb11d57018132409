#pragma once
// Reading described parameters (io/ParameterTable.h) from a scenario table: the default from the
// description, the hard range refused with the key, value and file position, a value outside
// the plausible range recorded as an input warning (Config::warn) with a hint when a bare number
// looks meant in another unit.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/Config.h"
#include "io/ParameterTable.h"

namespace dembreak {

/// Reads `p` from `cfg` in SI units: absent → `fallback` (written back, as every Config read);
/// outside `p.hard` → InputError; outside `p.plausible` → a warning.
double read_parameter(Config& cfg, const ParameterInfo& p, std::optional<double> fallback);
/// Reads `p` under another key (a servo target named by its wall).
double read_parameter(Config& cfg, std::string_view key, const ParameterInfo& p, std::optional<double> fallback);

/// Reads `p` when the key is given; none when absent (an optional key: absent leaves a value as it
/// is).
std::optional<double> read_parameter_if_given(Config& cfg, const ParameterInfo& p);
/// Reads the [x, y, z] parameter `p` in SI units: each component outside `p.hard` → InputError,
/// outside `p.plausible` → a warning naming the component.
Vec3 read_vector_parameter(Config& cfg, const ParameterInfo& p, std::optional<Vec3> fallback);

/// Reads the list parameter `p` (required, non-empty) in SI units, each element checked as a
/// single value.
std::vector<double> read_list_parameter(Config& cfg, const ParameterInfo& p);

/// Reads the list of points `p` ([[x, y, z], …] or, with `components` = 2, [[x, y], …]), each
/// coordinate checked as a single value.
std::vector<Vec3> read_points_parameter(Config& cfg, const ParameterInfo& p, int components);
/// Reads the list of whole numbers `p` (ball ids), each in `p.hard`.
std::vector<std::int64_t> read_id_list_parameter(Config& cfg, const ParameterInfo& p);

/// The warning for `given` (as written) = `value` (SI) outside `p.plausible`, or none inside it:
/// "50 (50 Pa) is outside the plausible range [0.1, 500] MPa; did you mean "50 MPa"?".
std::optional<std::string> plausibility_warning(const ParameterInfo& p, std::string_view given, bool bare_number,
                                                double value);

/// Reads the parameters of one settings struct by key, each into its member.
template <class S, std::size_t N>
class ParameterReader {
 public:
  ParameterReader(Config& cfg, const std::array<Parameter<S>, N>& parameters, S& into)
      : cfg_(cfg), parameters_(parameters), into_(into) {}

  /// Reads `key` with the description's default.
  double operator()(std::string_view key) { return read(find(key), std::nullopt); }
  /// Reads `key` with a default that another value sets (the description's default_text).
  double operator()(std::string_view key, double fallback) { return read(find(key), fallback); }
  /// Reads the [x, y, z] parameter `key` with the description's default (none: required).
  Vec3 vector(std::string_view key) {
    const Parameter<S>& p = find(key);
    const Vec3 v =
        read_vector_parameter(cfg_, p.info, p.info.required ? std::nullopt : std::optional<Vec3>(p.fallback_vector()));
    into_.*p.vector = v;
    return v;
  }
  /// … with a default that another value sets (none: required here).
  Vec3 vector(std::string_view key, std::optional<Vec3> fallback) {
    const Parameter<S>& p = find(key);
    const Vec3 v = read_vector_parameter(cfg_, p.info, fallback);
    into_.*p.vector = v;
    return v;
  }

 private:
  Config& cfg_;
  const std::array<Parameter<S>, N>& parameters_;
  S& into_;

  const Parameter<S>& find(std::string_view key) const {
    for (const Parameter<S>& p : parameters_)
      if (p.info.key == key) return p;
    throw std::logic_error("ParameterReader: '" + std::string(key) + "' has no description");
  }
  double read(const Parameter<S>& p, std::optional<double> fallback) {
    if (!fallback && !p.info.required) fallback = p.fallback();
    const double v = read_parameter(cfg_, p.info, fallback);
    p.assign(into_, v);
    return v;
  }
};

}  // namespace dembreak
