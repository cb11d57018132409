// Macro-properties of the DEM material as its own triaxial tests measured them, for the
// analytic comparisons of docs/model.md §8: Kirsch needs ν, Risnes C, φ and ν.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dembreak {

/// Which Poisson's ratio of the confined tests: from the wall positions (the laboratory reading)
/// or from the least-squares bulk strain of the balls; secant to q = 50 % of the peak (the
/// study's), or to 10 % (`_10`: the small increments of an elastic comparison, TriaxialAnalysis.h).
enum class PoissonSource { walls, bulk, walls_10, bulk_10 };

/// The summary.json key of each source: poisson, poisson_bulk, poisson_10, poisson_bulk_10.
const char* poisson_key(PoissonSource source);

struct MeasuredMaterial {
  std::string summary;                 ///< the summary.json the values came from
  double cohesion_Pa = 0.0;            ///< Mohr–Coulomb fit of the peaks, σ1 = C0 + N σ3
  double friction_angle_deg = 0.0;
  bool has_mohr_coulomb = false;       ///< false when the fit did not exist (fewer than two peaks, N ≤ 1)
  std::vector<double> fit_sigma3_Pa;   ///< the confinements of a refit (empty: the run's own fit)
  double poisson_ratio = 0.0;          ///< mean over the confined tests (σ3 > 0)
  PoissonSource poisson_source = PoissonSource::walls;
  std::vector<double> poisson_sigma3_Pa;  ///< the confinements averaged
};

/// Reads `path`: a summary.json of a run with a `triaxial` stage, a `dembreak calibrate` output
/// folder (its best iteration, named in calibration.json), or a folder holding a summary.json.
/// The unconfined test is left out of ν: its zero-stress walls follow protruding grains and read
/// values far above 0.5 (README, triaxial). With `fit_sigma3_max`, C and φ come from a new least-
/// squares fit (fit_mohr_coulomb) of the peaks with σ3 ≤ it: the envelope of a bonded packing is
/// concave, and a problem's plastic zone spans only part of the tested range. Throws InputError
/// naming the file and what is missing.
MeasuredMaterial read_measured_material(const std::string& path, PoissonSource source,
                                        std::optional<double> fit_sigma3_max = std::nullopt);

}  // namespace dembreak
