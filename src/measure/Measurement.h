#pragma once
// Average stress, porosity and coordination number in a region (docs/model.md §7): Love–Weber
// average of the contact forces on the particles whose centroid lies in the region (§7.1),
// cylindrical components about a vertical axis from per-particle rotation (§7.2), porosity from
// the particles' volume inside the region (§7.3). Compression positive throughout.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "region/ColumnPorosity.h"
#include "region/Region.h"

namespace dembreak {

class Simulation;

/// Symmetric Cartesian stress tensor [Pa], compression positive.
struct StressTensor {
  double xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0, xz = 0.0, yz = 0.0;
};

/// The same tensor in the basis e_r = (cos θ, sin θ, 0), e_θ = (−sin θ, cos θ, 0), e_z
/// (docs/model.md §7.2); rt = e_r·σ·e_θ, as the Kirsch field of §8a defines it.
struct CylindricalStressTensor {
  double rr = 0.0, tt = 0.0, zz = 0.0, rt = 0.0, rz = 0.0, tz = 0.0;
};

/// σ_cyl = Q σ Qᵀ at polar angle θ [rad] (docs/model.md §7.2).
CylindricalStressTensor to_cylindrical(const StressTensor& s, double theta);

struct MeasureSettings {
  /// Axis of the cylindrical components. Default: an annulus's own axis, otherwise the vertical
  /// line through the domain centre, where the study drills the hole (docs/model.md §0.1).
  std::optional<VerticalAxis> axis;
  /// δ of the column partition (docs/model.md §7.3).
  double lattice_spacing = 1e-4;
};

struct RegionMeasurement {
  std::size_t particles = 0;  ///< particles with their centroid in the region (the set S of §7.1)
  /// Touching or bonded contacts of the particles in S: ball–ball contacts count once per end
  /// in S, ball–wall contacts once (as PFC's measurement sphere counts them).
  std::size_t contacts = 0;
  std::size_t wall_contacts = 0;     ///< the ball–wall part of `contacts`
  /// Unbonded touching ball–ball contacts of S (once per end in S), and those of them at the
  /// Coulomb limit |F_s| = μ F_n (docs/model.md §1.1): where an "elastic" specimen yields.
  std::size_t frictional_contacts = 0, sliding_contacts = 0;
  double sliding_fraction = 0.0;  ///< sliding_contacts / frictional_contacts (0 if none)
  double coordination_number = 0.0;  ///< contacts / particles (0 for an empty region)
  double region_volume = 0.0;        ///< sphere volume, or cross-section area × specimen height
  double solid_volume = 0.0;         ///< Σ_p V(p ∩ region), every particle reaching into it
  double porosity = 0.0;             ///< n = 1 − solid_volume / region_volume (docs/model.md §7.3)
  StressTensor stress;               ///< Love–Weber average, Cartesian (docs/model.md §7.1)
  CylindricalStressTensor cylindrical_stress;  ///< each particle's term rotated at its θ, then summed (§7.2)
  VerticalAxis axis;                           ///< the axis `cylindrical_stress` refers to
};

/// Height of the vertical columns: the current separation of the walls with normals ±z (the
/// platens, docs/model.md §4.3), or the domain's z-extent when there are none.
double specimen_height(const Simulation& sim);

/// The specimen's extent in x–y, [x_lo, y_lo, x_hi, y_hi]: each side from the planar wall facing
/// ±x or ±y, else from the bounding square of a vertical cylinder wall around the specimen, else
/// from the domain. `planar_walls` says whether all four sides came from planar walls.
struct LateralExtent {
  std::array<double, 4> box{};
  bool planar_walls = false;
  /// The hole axis by default (docs/model.md §0.1): the centre of the extent.
  VerticalAxis centre() const { return {0.5 * (box[0] + box[2]), 0.5 * (box[1] + box[3])}; }
};
LateralExtent lateral_extent(const Simulation& sim);

/// The crushing model's local porosity (docs/model.md §6.4) of the model: the vertical column of
/// radius `column_radius` about (x_p, y_p) of each slot, spanning specimen_height, by the column
/// partition of §7.3 (lattice spacing `spacing`); local_column_porosity of region/ColumnPorosity.h on the
/// model's particles and cell. Same value as measure_region(DiscColumn) up to summation order.
std::vector<double> local_column_porosity(const Simulation& sim, std::span<const std::uint32_t> slots,
                                          double column_radius, double spacing,
                                          ColumnSum method = ColumnSum::automatic);

/// Measures one region on the forces of the last cycle (ContactStore::force_on_b, which holds
/// the linear and the bond force, and the walls' force_on_ball). Bond moments are not included
/// (docs/model.md §7.1). Periodic axes use the minimum image about the region's reference point.
RegionMeasurement measure_region(const Simulation& sim, const Region& region, const MeasureSettings& settings = {});

}  // namespace dembreak
