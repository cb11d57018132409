#pragma once
// `dembreak sweep FILE.toml`: a family of breakout cases from a sweep file (src/sweep/SweepPlan.h,
// docs/user-guide.md "Sweeps"), each run as its own `dembreak run` process of this binary, then
// tabulated (sweep.csv) and plotted (tools/plot_sweep.py); or its commands printed, or only its
// finished cases collected.
#include <filesystem>
#include <string>

namespace dembreak {

struct SweepOptions {
  std::filesystem::path file;
  std::filesystem::path out;  ///< empty: out/<the sweep file's name without .toml>
  std::size_t jobs = 0;       ///< runs at a time; 0: hardware threads / threads_per_job
  int threads_per_job = 1;
  bool quiet = false;
  bool print_commands = false;
  std::string phase;  ///< with print_commands: "genesis", "controls" or "cases" only; empty: all
  bool collect = false;
  bool figures = true;
};

/// Exit code of a sweep in which a run failed (the others ran; the failures were reported).
inline constexpr int sweep_failed_exit_code = 5;

/// Returns the exit code: 0, sweep_failed_exit_code, or 128 + the signal that stopped it. Throws
/// InputError for a bad sweep file or options.
int run_sweep(const SweepOptions& options);

}  // namespace dembreak
