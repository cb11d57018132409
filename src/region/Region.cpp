#include "region/Region.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dembreak {

namespace {
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
// Explicit for compilers without aggregate deduction (clang before 17, used by `make fuzz`).
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

/// hypot(Δx, Δy) < R, the membership of discs and rings. Away from the rim s² = Δx² + Δy² decides
/// it (s² and hypot are both within a few ulp, the margin is 1e-9 R²); hypot itself only at the
/// rim, where it costs most of a lattice point's work otherwise.
bool within_radius(double dx, double dy, double radius) {
  const double s2 = dx * dx + dy * dy, r2 = radius * radius;
  if (s2 < r2 * (1.0 - 1e-9)) return true;
  if (s2 > r2 * (1.0 + 1e-9)) return false;
  return std::hypot(dx, dy) < radius;
}

bool in_cross_section(const DiscColumn& d, double x, double y) { return within_radius(x - d.x, y - d.y, d.radius); }
bool in_cross_section(const RectangleColumn& r, double x, double y) {
  return x >= r.x_lo && x < r.x_hi && y >= r.y_lo && y < r.y_hi;
}
bool in_cross_section(const AnnularColumn& a, double x, double y) {
  // inner ≤ ρ < outer, ρ = hypot(Δx, Δy)
  const double dx = x - a.axis.x, dy = y - a.axis.y;
  if (within_radius(dx, dy, a.inner_radius) || !within_radius(dx, dy, a.outer_radius)) return false;
  if (a.theta_width >= 360.0) return true;
  const double theta = std::atan2(dy, dx) * 180.0 / std::numbers::pi;
  double offset = std::fmod(theta - a.theta_from, 360.0);
  if (offset < 0.0) offset += 360.0;
  return offset < a.theta_width;
}
bool in_cross_section(const SphereRegion&, double, double) { throw std::logic_error("a sphere is not a column"); }

/// Bounding box of the cross-section: {x_lo, y_lo, x_hi, y_hi}.
std::array<double, 4> bounding_box(const Region& region) {
  return std::visit(Overloaded{
                        [](const SphereRegion& s) {
                          return std::array{s.centre.x - s.radius, s.centre.y - s.radius, s.centre.x + s.radius,
                                            s.centre.y + s.radius};
                        },
                        [](const DiscColumn& d) {
                          return std::array{d.x - d.radius, d.y - d.radius, d.x + d.radius, d.y + d.radius};
                        },
                        [](const RectangleColumn& r) { return std::array{r.x_lo, r.y_lo, r.x_hi, r.y_hi}; },
                        [](const AnnularColumn& a) {
                          return std::array{a.axis.x - a.outer_radius, a.axis.y - a.outer_radius,
                                            a.axis.x + a.outer_radius, a.axis.y + a.outer_radius};
                        },
                    },
                    region);
}
}  // namespace

AnnularColumn annular_ring(VerticalAxis axis, double inner_radius, double outer_radius) {
  return {axis, inner_radius, outer_radius, 0.0, 360.0};
}

AnnularColumn annular_sector(VerticalAxis axis, double inner_radius, double outer_radius, double theta_centre_deg,
                             double width_deg) {
  return {axis, inner_radius, outer_radius, theta_centre_deg - 0.5 * width_deg, width_deg};
}

bool is_column(const Region& region) { return !std::holds_alternative<SphereRegion>(region); }

Vec3 reference_point(const Region& region) {
  return std::visit(Overloaded{
                        [](const SphereRegion& s) { return s.centre; },
                        [](const DiscColumn& d) { return Vec3{d.x, d.y, 0.0}; },
                        [](const RectangleColumn& r) { return Vec3{0.5 * (r.x_lo + r.x_hi), 0.5 * (r.y_lo + r.y_hi), 0.0}; },
                        [](const AnnularColumn& a) { return Vec3{a.axis.x, a.axis.y, 0.0}; },
                    },
                    region);
}

bool contains(const Region& region, const Vec3& x) {
  if (const auto* s = std::get_if<SphereRegion>(&region)) return norm(x - s->centre) < s->radius;
  return std::visit([&](const auto& shape) { return in_cross_section(shape, x.x, x.y); }, region);
}

double sphere_volume_or_column_area(const Region& region) {
  constexpr double pi = std::numbers::pi;
  return std::visit(Overloaded{
                        [](const SphereRegion& s) { return 4.0 / 3.0 * pi * s.radius * s.radius * s.radius; },
                        [](const DiscColumn& d) { return pi * d.radius * d.radius; },
                        [](const RectangleColumn& r) { return (r.x_hi - r.x_lo) * (r.y_hi - r.y_lo); },
                        [](const AnnularColumn& a) {
                          const double width = std::min(a.theta_width, 360.0) * pi / 180.0;
                          return 0.5 * width * (a.outer_radius * a.outer_radius - a.inner_radius * a.inner_radius);
                        },
                    },
                    region);
}

double sphere_lens_volume(double region_radius, double particle_radius, double distance) {
  // docs/model.md §7.3, sphere region, exact.
  const double rs = region_radius, r = particle_radius, d = distance;
  if (d >= rs + r) return 0.0;
  if (d <= std::abs(rs - r)) {
    const double m = std::min(r, rs);
    return 4.0 / 3.0 * std::numbers::pi * m * m * m;
  }
  const double h = rs + r - d;
  return std::numbers::pi * h * h * (d * d + 2.0 * d * r - 3.0 * r * r + 2.0 * d * rs + 6.0 * r * rs - 3.0 * rs * rs) /
         (12.0 * d);
}

namespace {
/// column_partial_volume for one cross-section type: the shape is resolved once per particle,
/// not once per lattice point.
template <class Shape>
double shape_partial_volume(const Shape& shape, double x, double y, double radius, double spacing) {
  const double volume = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  // Lattice points (i + ½)δ within the disc's bounding box (docs/model.md §7.3).
  auto first = [&](double lo) { return static_cast<long>(std::ceil(lo / spacing - 0.5)); };
  auto last = [&](double hi) { return static_cast<long>(std::floor(hi / spacing - 0.5)); };
  const long i0 = first(x - radius), i1 = last(x + radius), j0 = first(y - radius), j1 = last(y + radius);
  double total = 0.0, in_region = 0.0;
  for (long i = i0; i <= i1; ++i) {
    const double px = (static_cast<double>(i) + 0.5) * spacing;
    for (long j = j0; j <= j1; ++j) {
      const double py = (static_cast<double>(j) + 0.5) * spacing;
      const double s2 = (px - x) * (px - x) + (py - y) * (py - y);
      if (s2 >= radius * radius) continue;
      // The common δ² cancels in the rescaling; the chord 2 sqrt(R² − s²) is the weight.
      const double w = 2.0 * std::sqrt(radius * radius - s2);
      total += w;
      if (in_cross_section(shape, px, py)) in_region += w;
    }
  }
  if (total == 0.0) {
    const double px = (std::floor(x / spacing) + 0.5) * spacing, py = (std::floor(y / spacing) + 0.5) * spacing;
    return in_cross_section(shape, px, py) ? volume : 0.0;
  }
  return volume * (in_region / total);
}
}  // namespace

double column_partial_volume(const Region& region, double x, double y, double radius, double spacing) {
  if (!is_column(region)) throw std::logic_error("column_partial_volume needs a column region");
  const auto box = bounding_box(region);
  if (x + radius <= box[0] || x - radius >= box[2] || y + radius <= box[1] || y - radius >= box[3]) return 0.0;
  return std::visit([&](const auto& shape) { return shape_partial_volume(shape, x, y, radius, spacing); }, region);
}

}  // namespace dembreak
