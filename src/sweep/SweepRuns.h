#pragma once
// Running a sweep's runs (SweepPlan.h): each its own `dembreak run` process in its own folder, up
// to N at a time, a run only after the runs it needs; a run whose folder already holds it is not
// run again, one interrupted or killed resumes from its checkpoint, one that fails is reported and
// the others go on. Whether a folder holds a run is told by the scenario the run resolves to, which
// the scenario layer computes (SweepResolver): the folder's scenario.resolved.toml, which every
// `dembreak run` writes, must be that text, so a run made by hand from --print-commands counts, and
// one made under an earlier sweep file or base scenario does not.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sweep/SweepPlan.h"

namespace dembreak {

/// The text of scenario.resolved.toml a run's command gives now, or why it cannot be resolved (a
/// bad override: the run then fails with the scenario's own message).
struct SweepResolution {
  std::optional<std::string> text;
  std::string error;
};
using SweepResolver = std::function<SweepResolution(const SweepRun&)>;

/// The run's outputs are complete: summary.json is JSON with a `breakout` block (a case or a
/// control run), or with the saved specimen beside it (a genesis run).
bool sweep_run_complete(const SweepPlan& plan, const SweepRun& run);

enum class SweepFolder {
  current,     ///< holds this run (its scenario.resolved.toml is the run's)
  other,       ///< holds another run, or none
  unresolved,  ///< the run's scenario cannot be resolved now (SweepResolution::error)
};
SweepFolder sweep_folder_state(const SweepRun& run, const SweepResolver& resolve);

/// The newest checkpoint in a run's folder a resume can start from (interrupted.ckpt, written at a
/// signal, or the periodic checkpoint.ckpt); none when the folder has neither.
std::optional<std::filesystem::path> sweep_resume_checkpoint(const SweepRun& run);

struct SweepExecution {
  std::filesystem::path exe;  ///< the running binary's path, argv[0] of the runs (they run /proc/self/exe)
  std::size_t jobs = 1;
  int threads_per_job = 1;
  bool progress = true;  ///< a progress line, and a line per finished run, on stderr
};

struct SweepFailure {
  std::size_t run = 0;  ///< into SweepPlan::runs
  int exit_code = 0;    ///< -1: not run, a run it needs failed
  std::string message;  ///< the end of its stderr, or why it was not run
};

struct SweepOutcome {
  std::size_t ran = 0, done_before = 0;
  std::vector<SweepFailure> failures;
  int signal = 0;  ///< SIGINT or SIGTERM that stopped the sweep (its runs resume next time), or 0
};

/// Runs every run of the plan that its folder does not already hold. SIGINT and SIGTERM stop
/// starting runs and are passed on to the running ones, which checkpoint and stop; it returns once
/// they all have. A failure is reported on stderr when it happens, whatever `progress`.
SweepOutcome execute_sweep(const SweepPlan& plan, const SweepExecution& execution, const SweepResolver& resolve);

}  // namespace dembreak
