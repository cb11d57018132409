#pragma once
// Random sequential insertion of non-overlapping spheres, and radius expansion: the first two
// steps of specimen genesis (docs/model.md §5.1 steps 2–3).
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/Random.h"
#include "core/Vec3.h"
#include "engine/Simulation.h"
#include "specimen/SizeDistribution.h"

namespace dembreak {

struct PackSettings {
  Vec3 lo{}, hi{};          ///< region the spheres must lie in (whole spheres on walled axes)
  /// Cylindrical region about a vertical axis through (axis_x, axis_y) with radius
  /// cylinder_radius, between lo.z and hi.z; otherwise the box [lo, hi].
  bool cylinder = false;
  double axis_x = 0.0, axis_y = 0.0, cylinder_radius = 0.0;
  double radius_min = 0.0;  ///< full-size radius range, drawn uniformly [m]
  double radius_max = 0.0;
  /// Full-size radii from a tabulated curve instead of uniform on [radius_min, radius_max).
  std::optional<SizeDistribution> size_distribution;
  double radius_scale = 1.0;     ///< insert at radius_scale × R (0.5 = the study's half size)
  std::uint64_t count = 0;       ///< number of balls; 0 = from target_porosity
  double target_porosity = 0.0;  ///< porosity of the full-size balls in the region
  double density = 2650.0;
  double friction = 0.0;
  std::uint64_t max_attempts = 20000;  ///< insertion attempts per ball before giving up
};

/// Volume of the packing region (box or cylinder) [m³].
double pack_region_volume(const PackSettings& s);
/// Draws the full-size radii (seeded), largest first.
std::vector<double> draw_radii(const PackSettings& s, Random& rng);
/// Thrown out of pack_random when `stop_requested` turned true; the model is left untouched.
struct PackingStopped {};

/// Inserts balls at radius_scale × R; returns the number inserted. Throws InputError naming
/// the porosity/count if the region cannot take them. `stop_requested` is polled once per ball
/// (a signal during a long insertion).
std::size_t pack_random(Simulation& sim, const PackSettings& s, Random& rng,
                        const std::function<bool()>& stop_requested = {});
/// Multiplies every radius by `ratio` and updates masses.
void scale_radii(Simulation& sim, double ratio);
/// Grows every radius by `factor` over `cycles` cycles in `increments` equal ratio steps
/// (increments = cycles grows a little every cycle).
void expand_radii(Simulation& sim, double factor, std::uint64_t cycles, std::uint64_t increments);

}  // namespace dembreak
