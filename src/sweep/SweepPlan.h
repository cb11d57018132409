#pragma once
// A sweep file (docs/user-guide.md, "Sweeps") read into the runs it stands for: one base scenario
// run as a family of cases, each case a set of parameter values (overrides of scenario keys),
// each analysed against its own control run (the same case with crushing and bond failure off,
// docs/model.md §9 step 2), and optionally started from a genesis run's saved specimen shared by
// the cases with the same specimen-changing values. Every run is one `dembreak run` command with
// absolute paths and one folder named from its values, so the plan is the same on every machine
// and any run can go anywhere. No scenario is parsed here: the scenario layer checks the runs.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/Units.h"

namespace dembreak {

/// A swept quantity: its name (folder names, CSV column), the scenario keys it sets, the unit it
/// is shown in, and the runs its overrides enter.
struct SweepParameter {
  std::string name;
  std::vector<std::string> keys;  ///< dotted --set paths; each gets the value
  std::string unit;               ///< shown in; empty: as written
  Dimension dimension = Dimension::dimensionless;
  double unit_factor = 1.0;  ///< SI value of one `unit`
  bool genesis = false;      ///< enters the genesis run: the cases that share it share a specimen
  bool control = true;       ///< enters the control run
  bool case_run = true;      ///< enters the case itself
  std::string column() const { return unit.empty() ? name : name + "_" + unit; }
};

/// One value of a parameter in a case.
struct SweepValue {
  std::string toml;                 ///< the value as TOML, the text after `key=`
  std::string label;                ///< in folder names: "60MPa", "12.5mm", "7"
  std::string cell;                 ///< in sweep.csv, in the parameter's unit: "60"
  std::vector<std::string> extra;   ///< overrides that go with this value (`set` of a value table)
};

/// A case: a value, or none, for every parameter of the sweep, in their order.
struct SweepCase {
  std::vector<std::optional<SweepValue>> values;
};

enum class SweepRunKind { genesis, control, case_run };
const char* sweep_run_kind_name(SweepRunKind kind);

struct SweepRun {
  SweepRunKind kind = SweepRunKind::case_run;
  std::string name;                    ///< folder name: the values' labels, "base" without any
  std::filesystem::path dir;           ///< absolute: <out>/genesis|controls|cases/<name>
  std::filesystem::path scenario;      ///< absolute: the base or the genesis scenario
  std::vector<std::string> overrides;  ///< --set, in order
  std::vector<std::size_t> needs;      ///< runs (indices into SweepPlan::runs) that must finish first
  std::size_t case_index = 0;          ///< the (first) case it belongs to, in SweepPlan::cases
};

struct SweepPlan {
  std::filesystem::path file;  ///< the sweep file
  std::filesystem::path out;   ///< absolute
  std::filesystem::path base;
  std::optional<std::filesystem::path> genesis;
  std::string genesis_file = "specimen.ckpt";  ///< the genesis scenario's saved specimen
  std::string breakout_stage = "breakout";
  bool controls = false;
  std::vector<SweepParameter> parameters;
  std::vector<SweepCase> cases;
  /// Dependency order: genesis runs, then control runs, then cases (one per element of `cases`).
  std::vector<SweepRun> runs;
  /// The case run of each case.
  std::vector<std::size_t> case_runs;
};

/// Reads and checks a sweep file; every fault names its key (`file:line:column: key: …`) and
/// throws InputError. `out` is the sweep's output folder.
SweepPlan plan_sweep(const std::filesystem::path& file, const std::filesystem::path& out);

/// The command of a run: `exe run SCENARIO --out DIR --overwrite --quiet [--threads M] --set …`
/// (threads 0: the run's default). Every path absolute.
std::vector<std::string> sweep_run_command(const SweepRun& run, const std::filesystem::path& exe, int threads);

/// `text` as one POSIX shell word (unchanged when it holds only safe characters).
std::string shell_quote(const std::string& text);
/// The words as one shell command line.
std::string shell_command(const std::vector<std::string>& words);

}  // namespace dembreak
