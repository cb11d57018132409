#include "specimen/SpecimenMetrics.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace dembreak {

std::vector<std::uint32_t> contact_counts(Simulation& sim, double gap_tolerance) {
  sim.refresh_neighbors();
  const auto& p = sim.particles;
  std::vector<std::uint32_t> count(p.size(), 0);
  const auto& c = sim.contacts;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const std::uint32_t i = c.a[k], j = c.b[k];
    Vec3 d = p.position[j] - p.position[i];
    sim.domain.minimum_image(d);
    const double gap = norm(d) - p.radius[i] - p.radius[j];
    if (gap < gap_tolerance * std::min(p.radius[i], p.radius[j]) ||
        c.bond[k] >= 0) {
      ++count[i];
      ++count[j];
    }
  }
  for (const auto& w : sim.walls)
    for (const auto& wc : w.contacts)
      if (w.distance(p.position[wc.slot]) < p.radius[wc.slot] * (1.0 + gap_tolerance) &&
          w.within_extent(p.position[wc.slot]))
        ++count[wc.slot];
  return count;
}

std::size_t prune_floaters(Simulation& sim, std::uint32_t min_contacts, bool cascade, double gap_tolerance) {
  std::size_t removed = 0;
  for (;;) {
    const auto count = contact_counts(sim, gap_tolerance);
    std::vector<std::uint8_t> remove(count.size(), 0);
    std::size_t n = 0;
    for (std::size_t i = 0; i < count.size(); ++i)
      if (count[i] < min_contacts && !has_flag(sim.particles.flags[i], ParticleFlag::fixed_velocity)) {
        remove[i] = 1;
        ++n;
      }
    if (n == 0) return removed;
    sim.remove_particles(remove);
    removed += n;
    if (!cascade) return removed;
  }
}

double container_volume(const Simulation& sim) {
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    const Wall& c = sim.walls[w];
    if (!c.is_plane() && c.inside) return sim.wall_area(w) * 0.5 * c.radius;  // (2πRH)·R/2 = πR²H
  }
  double v = 1.0;
  for (int k = 0; k < 3; ++k) {
    double lo = sim.domain.lo[k], hi = sim.domain.hi[k];
    if (!sim.domain.periodic[k]) {
      bool has_lo = false, has_hi = false;
      for (const auto& w : sim.walls) {
        if (!w.is_plane()) continue;
        if (w.normal[k] > 1.0 - 1e-12) lo = w.point[k], has_lo = true;
        if (w.normal[k] < -1.0 + 1e-12) hi = w.point[k], has_hi = true;
      }
      if (!has_lo || !has_hi) return 0.0;
    }
    v *= hi - lo;
  }
  return v;
}

double specimen_porosity(const Simulation& sim) {
  const double volume = container_volume(sim);
  if (!(volume > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  double solid = 0.0;
  for (const double r : sim.particles.radius) solid += (4.0 / 3.0) * std::numbers::pi * r * r * r;
  return 1.0 - solid / volume;
}

}  // namespace dembreak
