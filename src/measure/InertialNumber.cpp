#include "measure/InertialNumber.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/Simulation.h"

namespace dembreak {

double wall_strain_rate(const Simulation& sim) {
  double rate = 0.0;
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    const Wall& wall = sim.walls[w];
    if (!wall.is_plane()) {
      if (wall.radius > 0.0) rate = std::max(rate, std::abs(wall.velocity) / wall.radius);
      continue;
    }
    // The facing plane nearest in front: a pair that closes at v_a + v_b strains the specimen
    // at that rate over their gap, however the two speeds are shared.
    const Wall* facing = nullptr;
    double gap = 0.0;
    for (const Wall& other : sim.walls) {
      if (!other.is_plane() || dot(other.normal, wall.normal) > -1.0 + 1e-12) continue;
      const double d = dot(other.point - wall.point, wall.normal);
      if (d > 0.0 && (facing == nullptr || d < gap)) facing = &other, gap = d;
    }
    if (facing != nullptr) {
      rate = std::max(rate, std::abs(wall.velocity + facing->velocity) / gap);
    } else if (wall.velocity != 0.0) {
      const double extent = std::abs(dot(sim.domain.hi - sim.domain.lo, wall.normal));
      if (extent > 0.0) rate = std::max(rate, std::abs(wall.velocity) / extent);
    }
  }
  return rate;
}

double inertial_number(const Simulation& sim) {
  const ParticleStore& p = sim.particles;
  if (p.size() == 0) return 0.0;
  const double rate = wall_strain_rate(sim);
  double stress = 0.0;
  std::size_t loaded = 0;
  for (std::size_t w = 0; w < sim.walls.size(); ++w)
    if (sim.walls[w].touching > 0) {
      stress += std::max(0.0, sim.wall_stress(w));
      ++loaded;
    }
  if (loaded == 0 || !(stress > 0.0) || rate == 0.0) return 0.0;
  double diameter = 0.0, density = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    diameter += 2.0 * p.radius[i];
    density += p.mass[i] / (4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i]);
  }
  const auto n = static_cast<double>(p.size());
  return rate * (diameter / n) * std::sqrt((density / n) / (stress / static_cast<double>(loaded)));
}

}  // namespace dembreak
