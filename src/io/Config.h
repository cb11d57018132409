#pragma once
// Typed, validated access to one TOML table of a scenario. Every read names the full dotted key
// and its file position in errors; missing keys get their default written back, so the table
// becomes the resolved scenario; `finish()` rejects keys nobody read.
#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/Vec3.h"
#include "io/Range.h"
#include "io/Units.h"

namespace dembreak {

class Config {
 public:
  /// `warnings` collects the input warnings of the whole scenario (its sub-tables share it); a
  /// new list when none is given.
  Config(toml::table& table, std::string path, std::shared_ptr<const std::string> file,
         std::shared_ptr<std::vector<std::string>> warnings = nullptr);

  double quantity(std::string_view key, Dimension dim, std::optional<double> fallback, Range range = {});
  double number(std::string_view key, std::optional<double> fallback, Range range = {}) {
    return quantity(key, Dimension::dimensionless, fallback, range);
  }
  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback, std::int64_t lo,
                       std::int64_t hi = std::numeric_limits<std::int64_t>::max());
  bool boolean(std::string_view key, bool fallback);
  std::string choice(std::string_view key, std::optional<std::string> fallback,
                     std::initializer_list<std::string_view> allowed);
  std::string choice(std::string_view key, std::optional<std::string> fallback,
                     std::span<const std::string_view> allowed);
  std::string string(std::string_view key, std::optional<std::string> fallback);
  /// The name of an output file or folder inside the run's output folder: a non-empty relative
  /// path without `..` components, and none of the run's own files (summary.json, history.csv,
  /// the checkpoints the runner writes, …), so that no stage writes outside --out or over another
  /// output.
  std::string output_name(std::string_view key, std::optional<std::string> fallback);
  /// The name of a file inside the run's output folder that the run itself writes (a figure's
  /// input): a non-empty relative path without `..` components, which may be one of the run's
  /// own files (history.csv).
  std::string run_file_name(std::string_view key, std::optional<std::string> fallback);
  /// The path of an input file or folder (a specimen, a size-distribution table). A relative
  /// path written in the scenario file is taken from the scenario file's folder, one given on the
  /// command line (`--set`) from the working directory; the absolute, normalised path is written
  /// back, so that the resolved scenario reads the same file from anywhere.
  std::string input_path(std::string_view key, std::optional<std::string> fallback);
  Vec3 vec3(std::string_view key, Dimension dim, std::optional<Vec3> fallback);
  std::array<bool, 3> bool3(std::string_view key, std::array<bool, 3> fallback);
  /// An array of strings (absent = `fallback`).
  std::vector<std::string> string_list(std::string_view key, std::vector<std::string> fallback);
  /// A required non-empty array of quantities, each converted to SI and checked against `range`.
  std::vector<double> quantity_list(std::string_view key, Dimension dim, Range range = {});
  /// A required non-empty array of integers, each in [lo, hi].
  std::vector<std::int64_t> integer_list(std::string_view key, std::int64_t lo,
                                         std::int64_t hi = std::numeric_limits<std::int64_t>::max());
  /// A required non-empty array of points, each an array of `components` (2 or 3) quantities.
  std::vector<Vec3> point_list(std::string_view key, Dimension dim, int components);
  /// The keys present in this table, in key order (toml++ keeps tables sorted).
  std::vector<std::string> keys() const;
  /// The value of `key` as written, of any type, marked as read (so `finish()` accepts it and
  /// suggests it for a misspelling); null when absent. For values whose shape the caller reads
  /// itself (a sweep's parameter values, which pass on to a scenario as written).
  toml::node* node(std::string_view key) {
    read_.insert(std::string(key));
    return table_->get(key);
  }

  bool has(std::string_view key) const { return table_->contains(key); }
  /// Records a default sub-table for a missing key (so the resolved scenario shows it).
  void insert_default(std::string_view key, toml::table value) {
    read_.insert(std::string(key));
    if (!table_->contains(key)) table_->insert(key, std::move(value));
  }
  bool is_table(std::string_view key) const {
    const toml::node* n = table_->get(key);
    return n && n->is_table();
  }
  /// Sub-table; created empty when absent.
  Config table(std::string_view key);
  std::vector<Config> array_of_tables(std::string_view key);

  /// Throws if the table holds a key that was never read.
  void finish() const;

  std::string key_path(std::string_view key) const;
  /// The dotted path of this table ("stages.3", "material").
  const std::string& address() const { return path_; }
  /// Names this table, and the tables read from it, by another dotted path in errors and warnings
  /// (a named stage as `stages.NAME`, the address --set takes).
  void address_as(std::string path) { path_ = std::move(path); }
  std::string where(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  /// Records "FILE:LINE:COLUMN: dotted.key: message": a value that runs but is suspect.
  void warn(std::string_view key, const std::string& message);
  /// The warnings of this table, its parent and every table sharing them, in reading order.
  const std::vector<std::string>& warnings() const { return *warnings_; }

 private:
  /// A misspelt name of this table in its parent (the table is absent, a near miss is there).
  struct AbsentTable {
    std::string where, key, wanted;
  };
  toml::table* table_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
  std::shared_ptr<std::vector<std::string>> warnings_;
  std::set<std::string, std::less<>> read_;
  std::optional<AbsentTable> absent_;
  /// Where the values that input_path() rewrote stood in the file, for later errors about them.
  std::map<std::string, toml::source_region, std::less<>> rewritten_;

  /// Stops on a missing required key; a misspelling of it, or of this table's own name, is
  /// reported first, at its position (a typo must not read as "missing").
  [[noreturn]] void missing(std::string_view key, std::string_view shape) const;
  /// The key of this table not read so far that is one slip from `key` (a plausible typo of it).
  std::optional<std::string> unread_near_miss(std::string_view key) const;

  const toml::node* get(std::string_view key);
  double to_si(std::string_view key, const toml::node& node, Dimension dim) const;
};

/// The TOML file at `file`; malformed TOML is an InputError at FILE:LINE:COLUMN.
toml::table parse_toml_file(const std::filesystem::path& file);

/// Applies `--set a.b.c=value` to a parsed table. Numeric path segments index arrays
/// (`stages.1.steps=200`). The value is TOML (`45`, `true`, `"45 MPa"`), or a bare string.
void apply_override(toml::table& root, const std::string& assignment);

}  // namespace dembreak
