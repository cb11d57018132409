#include "io/Config.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <cmath>

#include "core/Error.h"
#include "io/RunFiles.h"

namespace dembreak {

std::string Range::describe(double scale, std::string_view unit) const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  const std::string u = unit.empty() ? std::string() : fmt::format(" {}", unit);
  if (has_lo && has_hi)
    return fmt::format("{}{}, {}{}{}", lo_open ? "(" : "[", lo / scale, hi / scale, hi_open ? ")" : "]", u);
  if (has_lo) return fmt::format("{} {}{}", lo_open ? ">" : ">=", lo / scale, u);
  if (has_hi) return fmt::format("{} {}{}", hi_open ? "<" : "<=", hi / scale, u);
  return "any value";
}

Config::Config(toml::table& table, std::string path, std::shared_ptr<const std::string> file,
               std::shared_ptr<std::vector<std::string>> warnings)
    : table_(&table),
      path_(std::move(path)),
      file_(std::move(file)),
      warnings_(warnings ? std::move(warnings) : std::make_shared<std::vector<std::string>>()) {}

std::string Config::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string Config::where(std::string_view key) const {
  const toml::node* n = table_->get(key);
  const auto moved = rewritten_.find(key);
  const auto& src = moved != rewritten_.end() ? moved->second : (n ? n->source() : table_->source());
  std::string file = file_ ? *file_ : std::string("<scenario>");
  if (src.begin.line == 0) return file + " (command line or default)";
  return fmt::format("{}:{}:{}", file, src.begin.line, src.begin.column);
}

void Config::fail(std::string_view key, const std::string& message) const {
  throw InputError(fmt::format("{}: {}: {}", where(key), key_path(key), message));
}

void Config::warn(std::string_view key, const std::string& message) {
  warnings_->push_back(fmt::format("{}: {}: {}", where(key), key_path(key), message));
}

namespace {

/// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of two
/// neighbouring characters each cost 1 (the four common typing slips).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

/// The candidate closest to `word` if it is a plausible typo of it: one slip in a name of up to
/// five characters, two in a longer one (at most `most_slips`); never for one-letter names (x, y,
/// z are all one slip apart).
std::optional<std::string> closest(std::string_view word, const std::vector<std::string>& candidates,
                                   std::size_t most_slips = 2) {
  if (word.size() < 2) return std::nullopt;
  const std::size_t allowed = std::min<std::size_t>(word.size() <= 5 ? 1 : 2, most_slips);
  std::optional<std::string> best;
  std::size_t best_distance = allowed + 1;
  for (const std::string& c : candidates) {
    if (c == word || c.size() < 2) continue;
    const std::size_t dist = edit_distance(word, c);
    if (dist < best_distance) {
      best_distance = dist;
      best = c;
    }
  }
  return best;
}

}  // namespace

std::optional<std::string> Config::unread_near_miss(std::string_view key) const {
  std::vector<std::string> unread;
  for (const auto& [k, v] : *table_)
    if (!read_.count(k.str())) unread.emplace_back(k.str());
  // One slip only: an unread key may still be a valid one read later (radius_max is two slips
  // from radius_min).
  return closest(key, unread, 1);
}

void Config::missing(std::string_view key, std::string_view shape) const {
  if (const auto typo = unread_near_miss(key))
    fail(*typo, fmt::format("unknown key; did you mean '{}'? ({} is required and missing: {})", key, key_path(key),
                            shape));
  if (absent_)
    throw InputError(fmt::format("{}: {}: unknown key; did you mean '{}'? ({} is required and missing: {})",
                                 absent_->where, absent_->key, absent_->wanted, key_path(key), shape));
  fail(key, fmt::format("missing required key ({})", shape));
}

const toml::node* Config::get(std::string_view key) {
  read_.insert(std::string(key));
  return table_->get(key);
}

double Config::to_si(std::string_view key, const toml::node& node, Dimension dim) const {
  // Magnitudes the engine's arithmetic holds: no physical input of a DEM model in SI units lies
  // outside [1e-30, 1e30] (or is 0), and within it products of a few factors stay finite.
  constexpr double smallest = 1e-30, largest = 1e30;
  auto representable = [&](double v) {
    if (v != 0.0 && (std::abs(v) < smallest || std::abs(v) > largest))
      fail(key, fmt::format("value {} ({}) is outside the magnitudes the engine holds: 0 or |value| in [{:g}, {:g}] "
                            "in SI units",
                            v, dimension_name(dim), smallest, largest));
    return v;
  };
  if (auto v = node.value<double>(); v && (node.is_floating_point() || node.is_integer())) {
    if (!std::isfinite(*v)) fail(key, fmt::format("{} is not a finite number", *v));
    return representable(*v);
  }
  if (node.is_string()) {
    std::string err;
    const std::string text = *node.value<std::string>();
    if (auto q = parse_quantity(text, dim, err)) {
      if (!std::isfinite(*q)) fail(key, fmt::format("\"{}\" is not a finite quantity", text));
      return representable(*q);
    }
    fail(key, fmt::format("\"{}\": {}", text, err));
  }
  fail(key, fmt::format("expected a number or a quantity string for a {}", dimension_name(dim)));
}

double Config::quantity(std::string_view key, Dimension dim, std::optional<double> fallback, Range range) {
  const toml::node* n = get(key);
  double v;
  if (!n) {
    if (!fallback) missing(key, dimension_name(dim));
    v = *fallback;
    table_->insert(key, v);
  } else {
    v = to_si(key, *n, dim);
  }
  if (!range.contains(v)) fail(key, fmt::format("value {} is out of range: allowed {}", v, range.describe()));
  return v;
}

std::int64_t Config::integer(std::string_view key, std::optional<std::int64_t> fallback, std::int64_t lo,
                             std::int64_t hi) {
  const toml::node* n = get(key);
  std::int64_t v;
  if (!n) {
    if (!fallback) missing(key, "integer");
    v = *fallback;
    table_->insert(key, v);
  } else if (n->is_integer()) {
    v = *n->value<std::int64_t>();
  } else if (n->is_floating_point() && std::floor(*n->value<double>()) == *n->value<double>() &&
             std::abs(*n->value<double>()) < 9e15) {
    v = static_cast<std::int64_t>(*n->value<double>());
  } else {
    fail(key, "expected an integer");
  }
  if (v < lo || v > hi) fail(key, fmt::format("value {} is out of range: allowed [{}, {}]", v, lo, hi));
  return v;
}

bool Config::boolean(std::string_view key, bool fallback) {
  const toml::node* n = get(key);
  if (!n) {
    table_->insert(key, fallback);
    return fallback;
  }
  if (!n->is_boolean()) fail(key, "expected true or false");
  return *n->value<bool>();
}

std::string Config::string(std::string_view key, std::optional<std::string> fallback) {
  const toml::node* n = get(key);
  if (!n) {
    if (!fallback) missing(key, "string");
    table_->insert(key, *fallback);
    return *fallback;
  }
  if (!n->is_string()) fail(key, "expected a string");
  return *n->value<std::string>();
}

std::string Config::input_path(std::string_view key, std::optional<std::string> fallback) {
  const std::string given = string(key, std::move(fallback));
  if (given.empty()) fail(key, "must not be empty");
  std::filesystem::path path(given);
  if (path.is_relative()) {
    const toml::node* n = table_->get(key);
    const bool from_file = n && n->source().begin.line > 0 && file_;
    if (from_file) path = std::filesystem::path(*file_).parent_path() / path;
  }
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::absolute(path, ec).lexically_normal();
  if (ec) fail(key, fmt::format("'{}': cannot resolve the path: {}", given, ec.message()));
  const std::string out = resolved.string();
  if (const toml::node* n = table_->get(key)) rewritten_.insert_or_assign(std::string(key), n->source());
  table_->insert_or_assign(key, out);
  return out;
}

std::string Config::run_file_name(std::string_view key, std::optional<std::string> fallback) {
  const std::string name = string(key, std::move(fallback));
  if (name.empty()) fail(key, "must not be empty");
  // A name of blanks, or one that starts or ends with one, is a slip (a file nobody finds by name).
  if (name.find_first_not_of(" \t") == std::string::npos || std::isspace(static_cast<unsigned char>(name.front())) ||
      std::isspace(static_cast<unsigned char>(name.back())))
    fail(key, fmt::format("'{}' starts or ends with a blank; give the name without them", name));
  const std::filesystem::path path(name);
  if (path.is_absolute() || path.has_root_name() || path.has_root_directory())
    fail(key, fmt::format("'{}' is an absolute path; outputs go inside the run's --out folder: give a relative name",
                          name));
  for (const auto& part : path)
    if (part == "..")
      fail(key, fmt::format("'{}' leaves the run's --out folder ('..'); give a name inside it", name));
  if (path.lexically_normal() == ".") fail(key, "'.' is the run's --out folder itself; give a file name");
  return name;
}

std::string Config::output_name(std::string_view key, std::optional<std::string> fallback) {
  const std::string name = run_file_name(key, std::move(fallback));
  const std::string normal = std::filesystem::path(name).lexically_normal().string();
  const bool reserved = std::find(run_files::outputs.begin(), run_files::outputs.end(), normal) !=
                            run_files::outputs.end() ||
                        normal == run_files::crack_log || normal == run_files::crushing_log ||
                        normal == run_files::size_curve || run_files::is_checkpoint(normal);
  if (reserved) fail(key, fmt::format("'{}' is a file the run writes itself; choose another name", name));
  return name;
}

std::vector<std::string> Config::string_list(std::string_view key, std::vector<std::string> fallback) {
  const toml::node* n = get(key);
  if (!n) {
    toml::array a;
    for (const auto& v : fallback) a.push_back(v);
    table_->insert(key, std::move(a));
    return fallback;
  }
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array of strings");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    if (!e.is_string()) fail(key, "expected an array of strings");
    out.push_back(*e.value<std::string>());
  }
  return out;
}

std::vector<double> Config::quantity_list(std::string_view key, Dimension dim, Range range) {
  const toml::node* n = get(key);
  if (!n) missing(key, fmt::format("array of values, {}", dimension_name(dim)));
  const toml::array* a = n->as_array();
  if (!a || a->empty()) fail(key, fmt::format("expected a non-empty array of values ({})", dimension_name(dim)));
  std::vector<double> out;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const double v = to_si(key, *a->get(k), dim);
    if (!range.contains(v)) fail(key, fmt::format("element {} = {} is out of range {}", k, v, range.describe()));
    out.push_back(v);
  }
  return out;
}

std::vector<std::int64_t> Config::integer_list(std::string_view key, std::int64_t lo, std::int64_t hi) {
  const toml::node* n = get(key);
  if (!n) fail(key, "missing required key (array of integers)");
  const toml::array* a = n->as_array();
  if (!a || a->empty()) fail(key, "expected a non-empty array of integers");
  std::vector<std::int64_t> out;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    if (!e.is_integer()) fail(key, fmt::format("element {} is not an integer", k));
    const std::int64_t v = *e.value<std::int64_t>();
    if (v < lo || v > hi) fail(key, fmt::format("element {} = {} is out of range: allowed [{}, {}]", k, v, lo, hi));
    out.push_back(v);
  }
  return out;
}

std::vector<Vec3> Config::point_list(std::string_view key, Dimension dim, int components) {
  const toml::node* n = get(key);
  const std::string shape = fmt::format("array of [{}] points ({})", components == 2 ? "x, y" : "x, y, z",
                                        dimension_name(dim));
  if (!n) missing(key, shape);
  const toml::array* a = n->as_array();
  if (!a || a->empty()) fail(key, "expected a non-empty " + shape);
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::array* e = a->get(k)->as_array();
    if (!e || e->size() != static_cast<std::size_t>(components))
      fail(key, fmt::format("element {} is not an array of {} values; expected an {}", k, components, shape));
    Vec3 v{};
    for (int c = 0; c < components; ++c) v[c] = to_si(key, *e->get(static_cast<std::size_t>(c)), dim);
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> Config::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : *table_) out.emplace_back(k.str());
  return out;
}

std::string Config::choice(std::string_view key, std::optional<std::string> fallback,
                           std::initializer_list<std::string_view> allowed) {
  return choice(key, std::move(fallback), std::span<const std::string_view>(allowed.begin(), allowed.size()));
}

std::string Config::choice(std::string_view key, std::optional<std::string> fallback,
                           std::span<const std::string_view> allowed) {
  const std::string v = string(key, std::move(fallback));
  for (auto a : allowed)
    if (a == v) return v;
  std::string list;
  std::vector<std::string> names;
  for (auto a : allowed) {
    list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
    names.emplace_back(a);
  }
  const auto meant = closest(v, names);
  fail(key, fmt::format("\"{}\" is not one of {}{}", v, list, meant ? fmt::format("; did you mean \"{}\"?", *meant) : ""));
}

Vec3 Config::vec3(std::string_view key, Dimension dim, std::optional<Vec3> fallback) {
  const toml::node* n = get(key);
  if (!n) {
    if (!fallback) missing(key, "array of 3 values");
    table_->insert(key, toml::array{fallback->x, fallback->y, fallback->z});
    return *fallback;
  }
  const toml::array* arr = n->as_array();
  if (!arr || arr->size() != 3) fail(key, fmt::format("expected an array of 3 values ({})", dimension_name(dim)));
  Vec3 v;
  for (int k = 0; k < 3; ++k) v[k] = to_si(key, *arr->get(static_cast<std::size_t>(k)), dim);
  return v;
}

std::array<bool, 3> Config::bool3(std::string_view key, std::array<bool, 3> fallback) {
  const toml::node* n = get(key);
  if (!n) {
    table_->insert(key, toml::array{fallback[0], fallback[1], fallback[2]});
    return fallback;
  }
  const toml::array* arr = n->as_array();
  if (!arr || arr->size() != 3) fail(key, "expected an array of 3 booleans");
  std::array<bool, 3> v{};
  for (std::size_t k = 0; k < 3; ++k) {
    const toml::node* e = arr->get(k);
    if (!e->is_boolean()) fail(key, "expected an array of 3 booleans");
    v[k] = *e->value<bool>();
  }
  return v;
}

Config Config::table(std::string_view key) {
  const toml::node* n = get(key);
  std::optional<std::string> typo;
  if (!n) {
    typo = unread_near_miss(key);
    table_->insert(key, toml::table{});
  } else if (!n->is_table()) {
    fail(key, "expected a table");
  }
  Config child(*table_->get(key)->as_table(), key_path(key), file_, warnings_);
  if (typo) child.absent_ = AbsentTable{where(*typo), key_path(*typo), std::string(key)};
  return child;
}

std::vector<Config> Config::array_of_tables(std::string_view key) {
  const toml::node* n = get(key);
  std::vector<Config> out;
  if (!n) return out;
  toml::array* arr = table_->get(key)->as_array();
  if (!arr) fail(key, "expected an array of tables ([[" + std::string(key) + "]])");
  for (std::size_t k = 0; k < arr->size(); ++k) {
    toml::table* t = arr->get(k)->as_table();
    if (!t) fail(key, fmt::format("element {} is not a table", k));
    out.emplace_back(*t, fmt::format("{}.{}", key_path(key), k), file_, warnings_);
  }
  return out;
}

void Config::finish() const {
  for (const auto& [k, v] : *table_) {
    if (read_.count(k.str())) continue;
    std::string known;
    for (const auto& r : read_) known += (known.empty() ? "" : ", ") + r;
    const auto meant = closest(k.str(), std::vector<std::string>(read_.begin(), read_.end()));
    fail(k.str(), fmt::format("unknown key{} (known keys here: {})", meant ? fmt::format("; did you mean '{}'?", *meant) : "",
                              known));
  }
}

toml::table parse_toml_file(const std::filesystem::path& file) {
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: malformed TOML: {}", file.string(), e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
}

namespace {
/// An array element by index ("3") or, in an array of tables, by the `name` of the table
/// ("far-field"), so that `stages.far-field.targets.x` addresses a stage without counting.
std::size_t parse_index(const std::string& path, const std::string& part, const toml::array& array) {
  std::size_t idx = 0;
  const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), idx);
  if (ec == std::errc() && ptr == part.data() + part.size() && !part.empty()) return idx;
  std::vector<std::size_t> hits;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < array.size(); ++k) {
    const auto* t = array.get(k)->as_table();
    if (!t) continue;
    if (const auto name = (*t)["name"].value<std::string>()) {
      names.push_back(*name);
      if (*name == part) hits.push_back(k);
    }
  }
  if (hits.size() == 1) return hits.front();
  if (hits.size() > 1)
    throw InputError(fmt::format("--set {}: {} elements are named '{}'; address one by its index", path, hits.size(), part));
  throw InputError(fmt::format("--set {}: '{}' is neither an array index (0, 1, ...) nor the name of an element{}", path,
                               part, names.empty() ? std::string() : fmt::format(" (names: {})", fmt::join(names, ", "))));
}
}  // namespace

void apply_override(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(fmt::format("--set '{}': expected key=value", assignment));
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  toml::node* cur = &root;
  std::string seg;
  std::vector<std::string> segs;
  for (std::size_t s = 0, e; s <= path.size(); s = e + 1) {
    e = path.find('.', s);
    if (e == std::string::npos) e = path.size();
    segs.push_back(path.substr(s, e - s));
  }
  for (std::size_t k = 0; k + 1 < segs.size(); ++k) {
    const std::string& part = segs[k];
    if (auto* t = cur->as_table()) {
      if (!t->contains(part)) t->insert(part, toml::table{});
      cur = t->get(part);
    } else if (auto* a = cur->as_array()) {
      const std::size_t idx = parse_index(path, part, *a);
      if (idx >= a->size())
        throw InputError(fmt::format("--set {}: index {} is past the end ({} elements)", path, idx, a->size()));
      cur = a->get(idx);
    } else {
      throw InputError(fmt::format("--set {}: '{}' holds a value, not a table or array", path,
                                   k == 0 ? std::string("(root)") : segs[k - 1]));
    }
  }
  toml::node_view<toml::node> value;
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("v", text);
  }
  const std::string& last = segs.back();
  if (auto* t = cur->as_table()) {
    t->insert_or_assign(last, *parsed.get("v"));
  } else if (auto* a = cur->as_array()) {
    const std::size_t idx = parse_index(path, last, *a);
    if (idx >= a->size()) throw InputError(fmt::format("--set {}: index {} is past the end", path, idx));
    a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(idx), *parsed.get("v"));
  } else {
    throw InputError(fmt::format("--set {}: parent is not a table", path));
  }
}

}  // namespace dembreak
