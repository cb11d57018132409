#include "io/ParameterTable.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "io/ParameterReader.h"

namespace dembreak {

namespace {

/// A value in the reference: whole numbers below 10⁹ in full, others to 6 significant digits.
std::string shown(double v) {
  if (std::floor(v) == v && std::abs(v) < 1e9) return fmt::format("{:.0f}", v);
  return fmt::format("{:.6g}", v);
}

std::string range_text(const Range& r, double scale, int components) {
  if (components != 1 && (std::isfinite(r.lo) || std::isfinite(r.hi))) return "each " + range_text(r, scale, 1);
  const bool has_lo = std::isfinite(r.lo), has_hi = std::isfinite(r.hi);
  if (has_lo && has_hi)
    return fmt::format("{}{}, {}{}", r.lo_open ? "(" : "[", shown(r.lo / scale), shown(r.hi / scale), r.hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{} {}", r.lo_open ? ">" : "≥", shown(r.lo / scale));
  if (has_hi) return fmt::format("{} {}", r.hi_open ? "<" : "≤", shown(r.hi / scale));
  return "any";
}

std::string_view shown_unit(const ParameterInfo& p) { return p.unit.empty() ? internal_unit(p.dimension) : p.unit; }

/// `n` as written in the scenario, and whether it is a bare number (no unit).
std::pair<std::string, bool> as_written(const toml::node& n, double value) {
  if (const auto s = n.value_exact<std::string>()) return {*s, false};
  if (const auto i = n.value_exact<std::int64_t>()) return {fmt::format("{}", *i), true};
  return {fmt::format("{}", n.value<double>().value_or(value)), true};
}

}  // namespace

std::optional<std::string> plausibility_warning(const ParameterInfo& p, std::string_view given, bool bare_number,
                                                double value) {
  if (p.plausible.contains(value)) return std::nullopt;
  const std::string_view unit = shown_unit(p);
  const double scale = unit_factor(p.unit, p.dimension);
  const std::string_view internal = internal_unit(p.dimension);
  std::string text = fmt::format("{} ({}{}{}) is outside the plausible range {}", given, value, internal.empty() ? "" : " ",
                                 internal, p.plausible.describe(scale, unit));
  // A bare number of a dimensioned key is taken in the internal unit (SI); the unit that brings
  // it into the range is the likely intent (`targets.x = 50` meant as 50 MPa). The described unit
  // is tried first. A dimensionless value has no unit to have meant ("3 %" for a friction of 3
  // would be a guess).
  if (bare_number && !p.integer && p.dimension != Dimension::dimensionless) {
    std::vector<UnitScale> candidates{{p.unit, scale}};
    for (const UnitScale& u : units_of(p.dimension)) candidates.push_back(u);
    for (const UnitScale& u : candidates)
      if (!u.symbol.empty() && u.factor != 1.0 && p.plausible.contains(value * u.factor)) {
        text += fmt::format("; did you mean \"{} {}\"?", given, u.symbol);
        break;
      }
  }
  return text;
}

double read_parameter(Config& cfg, std::string_view key, const ParameterInfo& p, std::optional<double> fallback) {
  const bool given = cfg.has(key);
  double v = 0.0;
  if (p.integer) {
    constexpr auto lowest = std::numeric_limits<std::int64_t>::min(), highest = std::numeric_limits<std::int64_t>::max();
    const std::int64_t lo =
        std::isfinite(p.hard.lo) ? static_cast<std::int64_t>(p.hard.lo) + (p.hard.lo_open ? 1 : 0) : lowest;
    const std::int64_t hi =
        std::isfinite(p.hard.hi) ? static_cast<std::int64_t>(p.hard.hi) - (p.hard.hi_open ? 1 : 0) : highest;
    const std::optional<std::int64_t> whole =
        fallback ? std::optional<std::int64_t>(static_cast<std::int64_t>(std::llround(*fallback))) : std::nullopt;
    v = static_cast<double>(cfg.integer(key, whole, lo, hi));
  } else if (!p.refusal.empty()) {
    v = cfg.quantity(key, p.dimension, fallback);
    if (!p.hard.contains(v)) {
      const std::string_view internal = internal_unit(p.dimension);
      cfg.fail(key, fmt::format("{}{}{} {}", v, internal.empty() ? "" : " ", internal, p.refusal));
    }
  } else {
    v = cfg.quantity(key, p.dimension, fallback, p.hard);
  }
  if (!given) return v;
  const auto [text, bare] = as_written(*cfg.node(key), v);
  if (const auto w = plausibility_warning(p, text, bare, v)) cfg.warn(key, *w);
  return v;
}

double read_parameter(Config& cfg, const ParameterInfo& p, std::optional<double> fallback) {
  return read_parameter(cfg, p.key, p, fallback);
}

std::optional<double> read_parameter_if_given(Config& cfg, const ParameterInfo& p) {
  if (!cfg.has(p.key)) return std::nullopt;
  return read_parameter(cfg, p, std::nullopt);
}

std::vector<double> read_list_parameter(Config& cfg, const ParameterInfo& p) {
  const std::vector<double> values = cfg.quantity_list(p.key, p.dimension, p.hard);
  const toml::array& written = *cfg.node(p.key)->as_array();
  for (std::size_t k = 0; k < values.size(); ++k) {
    const auto [text, bare] = as_written(*written.get(k), values[k]);
    if (const auto w = plausibility_warning(p, text, bare, values[k]))
      cfg.warn(p.key, fmt::format("element {}: {}", k, *w));
  }
  return values;
}

std::vector<Vec3> read_points_parameter(Config& cfg, const ParameterInfo& p, int components) {
  const std::vector<Vec3> points = cfg.point_list(p.key, p.dimension, components);
  const std::string_view internal = internal_unit(p.dimension);
  for (std::size_t k = 0; k < points.size(); ++k)
    for (int c = 0; c < components; ++c) {
      const double v = points[k][c];
      if (!p.hard.contains(v))
        cfg.fail(p.key, fmt::format("element {} {} = {}{}{} is out of range: allowed {}", k, "xyz"[c], v,
                                    internal.empty() ? "" : " ", internal,
                                    p.hard.describe(unit_factor(p.unit, p.dimension), shown_unit(p))));
      const toml::node& n = *cfg.node(p.key)->as_array()->get(k)->as_array()->get(static_cast<std::size_t>(c));
      const auto [text, bare] = as_written(n, v);
      if (const auto w = plausibility_warning(p, text, bare, v))
        cfg.warn(p.key, fmt::format("element {} {}: {}", k, "xyz"[c], *w));
    }
  return points;
}

std::vector<std::int64_t> read_id_list_parameter(Config& cfg, const ParameterInfo& p) {
  return cfg.integer_list(p.key, static_cast<std::int64_t>(p.hard.lo), static_cast<std::int64_t>(p.hard.hi));
}

Vec3 read_vector_parameter(Config& cfg, const ParameterInfo& p, std::optional<Vec3> fallback) {
  const bool given = cfg.has(p.key);
  const Vec3 v = cfg.vec3(p.key, p.dimension, fallback);
  if (!given) return v;
  const std::string_view internal = internal_unit(p.dimension);
  for (int k = 0; k < 3; ++k)
    if (!p.hard.contains(v[k]))
      cfg.fail(p.key, fmt::format("component {} = {}{}{} is out of range: allowed {}", "xyz"[k], v[k],
                                  internal.empty() ? "" : " ", internal,
                                  p.hard.describe(unit_factor(p.unit, p.dimension), shown_unit(p))));
  const toml::array& written = *cfg.node(p.key)->as_array();
  for (int k = 0; k < 3; ++k) {
    const auto [text, bare] = as_written(*written.get(static_cast<std::size_t>(k)), v[k]);
    if (const auto w = plausibility_warning(p, text, bare, v[k]))
      cfg.warn(p.key, fmt::format("component {}: {}", "xyz"[k], *w));
  }
  return v;
}

std::string parameters_markdown(const std::vector<DescribedParameter>& rows) {
  std::string out = "| table / key | unit | default | allowed (else refused) | plausible (else a warning) | meaning |\n"
                    "|---|---|---|---|---|---|\n";
  for (const DescribedParameter& r : rows) {
    const ParameterInfo& p = r.info;
    const double scale = unit_factor(p.unit, p.dimension);
    const std::string fallback =
        !p.default_text.empty() ? std::string(p.default_text)
        : p.required            ? std::string("required")
        : r.vector_fallback     ? fmt::format("[{}, {}, {}]", shown(r.vector_fallback->x / scale),
                                              shown(r.vector_fallback->y / scale), shown(r.vector_fallback->z / scale))
                                : shown(r.fallback / scale);
    const std::string_view unit = shown_unit(p);
    out += fmt::format("| {}{}`{}` | {} | {} | {} | {} | {} |\n", r.table, r.table.empty() ? "" : " ", p.key,
                       unit.empty() ? "–" : unit, fallback, range_text(p.hard, scale, p.components), range_text(p.plausible, scale, p.components),
                       p.meaning);
  }
  return out;
}

}  // namespace dembreak
