#pragma once
// sweep.csv: one row per finished case of a sweep, built from the case folders alone (so a sweep
// run anywhere, by `dembreak sweep` or by hand from its --print-commands, tabulates the same): the
// case's parameter values, every breakout metric of its summary.json (docs/model.md §9), the far
// field its walls reached, the specimen's size and mean grain diameter, and the wall-clock time.
#include <string>
#include <vector>

#include "sweep/SweepPlan.h"
#include "sweep/SweepRuns.h"

namespace dembreak {

/// The metric columns after the parameters' (docs/user-guide.md, "Sweeps"), SI units in the names.
const std::vector<std::string>& sweep_metric_columns();

struct SweepTable {
  std::string csv;
  std::size_t rows = 0;
  /// Cases left out (not finished, or made under another sweep file or base scenario) and rows
  /// whose folder could not be checked, one line each.
  std::vector<std::string> notes;
};

/// The table of the plan's finished cases, in the plan's order. A case whose folder holds another
/// run (its scenario.resolved.toml is not the one the sweep asks for now) is left out with a note;
/// one whose scenario cannot be resolved here (its genesis' specimen is missing) is kept with one.
SweepTable collect_sweep(const SweepPlan& plan, const SweepResolver& resolve);

}  // namespace dembreak
