#pragma once
// `dembreak calibrate FILE.toml` (issue 7): iterates a triaxial scenario, changing named
// micro-parameters within bounds until macro-properties from its `triaxial` stage meet their
// targets. The search is deterministic (alternating one-dimensional secant updates, see
// Calibration.cpp), every iteration is kept, and a stopped calibration resumes.
#include <filesystem>
#include <string>
#include <vector>

namespace dembreak {

struct CalibrationOptions {
  std::filesystem::path file;     ///< the calibration TOML
  std::filesystem::path out_dir;  ///< iteration_<k>/ folders, calibration.csv, calibrated.toml
  bool quiet = false;
  std::vector<std::string> overrides;  ///< --set for every run, after the file's `set`
};

/// Exit code of a calibration whose targets were not all met (out of reach or iteration cap).
inline constexpr int calibration_not_reached_exit_code = 4;

/// Runs the calibration; returns 0 when every target is met, calibration_not_reached_exit_code
/// otherwise (with the best parameters written and the reason printed). Throws InputError for a
/// bad calibration file and SimulationError when a run fails.
int run_calibration(const CalibrationOptions& options);

}  // namespace dembreak
