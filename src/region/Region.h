#pragma once
// Measurement regions (docs/model.md §7.1) and the particle volume inside each (docs/model.md §7.3).
// A sphere is a ball in space; the other shapes are vertical columns through the whole specimen
// height, given by their horizontal cross-section Ω: a disc, an axis-aligned rectangle, or an
// annulus (full ring or sector) about a vertical axis such as the borehole axis.
#include <variant>

#include "core/Vec3.h"

namespace dembreak {

/// A line parallel to z through (x, y): the borehole axis (docs/model.md §0.1).
struct VerticalAxis {
  double x = 0.0, y = 0.0;
};

struct SphereRegion {
  Vec3 centre{};
  double radius = 0.0;
};

/// Column with a disc cross-section: centre (x, y), radius.
struct DiscColumn {
  double x = 0.0, y = 0.0, radius = 0.0;
};

/// Column with the rectangle [x_lo, x_hi) × [y_lo, y_hi) as cross-section.
struct RectangleColumn {
  double x_lo = 0.0, y_lo = 0.0, x_hi = 0.0, y_hi = 0.0;
};

/// Column with an annular cross-section about `axis`: inner_radius ≤ ρ < outer_radius and polar
/// angle θ = atan2(y − y0, x − x0) in [theta_from, theta_from + theta_width) degrees, measured
/// from +x (σH) counter-clockwise. theta_width = 360 is a full ring.
struct AnnularColumn {
  VerticalAxis axis{};
  double inner_radius = 0.0, outer_radius = 0.0;
  double theta_from = 0.0, theta_width = 360.0;
};

using Region = std::variant<SphereRegion, DiscColumn, RectangleColumn, AnnularColumn>;

/// Full annular ring r ∈ [inner, outer) about the axis (the Risnes regions of §7.1).
AnnularColumn annular_ring(VerticalAxis axis, double inner_radius, double outer_radius);
/// Annular sector of angular width `width_deg` centred on `theta_centre_deg` (the Kirsch
/// regions of §7.1, e.g. 3 mm × 15°).
AnnularColumn annular_sector(VerticalAxis axis, double inner_radius, double outer_radius, double theta_centre_deg,
                             double width_deg);

bool is_column(const Region& region);
/// Point of the region the periodic minimum image is taken about (centre or axis).
Vec3 reference_point(const Region& region);
/// Whether a particle centroid lies in the region (columns look at x and y only). Boundaries
/// are half-open so that adjacent rings, sectors and rectangles share no particle.
bool contains(const Region& region, const Vec3& x);
/// Volume of a sphere region, or the cross-section area of a column (times the height: §7.3).
double sphere_volume_or_column_area(const Region& region);

/// Volume of a particle (radius r) inside a sphere region (radius R_s) at centre distance d,
/// exact (docs/model.md §7.3).
double sphere_lens_volume(double region_radius, double particle_radius, double distance);

/// V(p ∩ column) of docs/model.md §7.3 by the fixed global square lattice of spacing δ: points
/// ((i + ½)δ, (j + ½)δ) inside the particle's disc weigh 2 sqrt(R² − s²) δ², rescaled so that
/// the particle's weights sum to (4/3)πR³; the points inside Ω count. A particle too small to
/// cover a lattice point puts its whole volume on the point of the cell holding its centre.
/// `region` must be a column; (x, y) is the particle centre.
double column_partial_volume(const Region& region, double x, double y, double radius, double spacing);

}  // namespace dembreak
