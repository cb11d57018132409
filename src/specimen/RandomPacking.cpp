#include "specimen/RandomPacking.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "core/Error.h"

namespace dembreak {

double pack_region_volume(const PackSettings& s) {
  const Vec3 len = s.hi - s.lo;
  return s.cylinder ? std::numbers::pi * s.cylinder_radius * s.cylinder_radius * len.z : len.x * len.y * len.z;
}

std::vector<double> draw_radii(const PackSettings& s, Random& rng) {
  std::vector<double> radii;
  auto draw = [&](Random& g) {
    return s.size_distribution ? s.size_distribution->draw(g) : g.uniform(s.radius_min, s.radius_max);
  };
  const double region = pack_region_volume(s);
  if (s.count > 0) {
    radii.reserve(s.count);
    for (std::uint64_t k = 0; k < s.count; ++k) radii.push_back(draw(rng));
  } else {
    // Σ (4/3)π R³ = (1 − n_t) V (docs/model.md §5.1 step 2).
    const double solid = (1.0 - s.target_porosity) * region;
    double vol = 0.0;
    while (vol < solid) {
      const double r = draw(rng);
      const double v = (4.0 / 3.0) * std::numbers::pi * r * r * r;
      if (vol + v > solid && vol + 0.5 * v > solid) break;
      radii.push_back(r);
      vol += v;
    }
  }
  std::stable_sort(radii.begin(), radii.end(), std::greater<>());
  return radii;
}

std::size_t pack_random(Simulation& sim, const PackSettings& s, Random& rng,
                        const std::function<bool()>& stop_requested) {
  const std::vector<double> radii = draw_radii(s, rng);
  if (radii.empty()) return 0;
  const double rmax = radii.front() * s.radius_scale;
  const auto& periodic = sim.domain.periodic;
  // The balls of earlier stages that a new ball in the region could reach: within their radius
  // plus the largest new one of the region's box on every walled axis. A new ball must not
  // overlap them either (a second pack next to or over an earlier one); none in the first pack.
  const ParticleStore& existing = sim.particles;
  std::vector<std::uint32_t> near;
  double near_rmax = 0.0;
  for (std::size_t i = 0; i < existing.size(); ++i) {
    const double reach = existing.radius[i] + rmax;
    bool close = true;
    for (int a = 0; a < 3 && close; ++a)
      close = periodic[a] || (existing.position[i][a] > s.lo[a] - reach && existing.position[i][a] < s.hi[a] + reach);
    if (!close) continue;
    near.push_back(static_cast<std::uint32_t>(i));
    near_rmax = std::max(near_rmax, existing.radius[i]);
  }
  // Cells of at least the largest contact distance, so that a candidate's overlaps lie in the 27
  // cells about it.
  const double h = std::max(2.0 * rmax, rmax + near_rmax);
  const Vec3 len = s.hi - s.lo;
  std::array<long, 3> n{};
  for (int k = 0; k < 3; ++k) n[k] = std::max(1L, static_cast<long>(len[k] / h));
  auto cell_of = [&](const Vec3& x, int k) {
    long c = static_cast<long>((x[k] - s.lo[k]) / len[k] * static_cast<double>(n[k]));
    return std::clamp(c, 0L, n[k] - 1);
  };
  auto key = [&](long cx, long cy, long cz) { return (cz * n[1] + cy) * n[0] + cx; };
  std::unordered_map<long, std::vector<std::uint32_t>> grid;
  std::vector<Vec3> placed;
  std::vector<double> placed_r;
  // The nearby balls of the model come first; the new balls follow from first_new.
  for (const std::uint32_t i : near) {
    grid[key(cell_of(existing.position[i], 0), cell_of(existing.position[i], 1), cell_of(existing.position[i], 2))]
        .push_back(static_cast<std::uint32_t>(placed.size()));
    placed.push_back(existing.position[i]);
    placed_r.push_back(existing.radius[i]);
  }
  const std::size_t first_new = placed.size();

  for (std::size_t k = 0; k < radii.size(); ++k) {
    if (stop_requested && stop_requested()) throw PackingStopped{};
    const double r = radii[k] * s.radius_scale;
    bool ok = false;
    Vec3 x;
    for (std::uint64_t attempt = 0; attempt < s.max_attempts && !ok; ++attempt) {
      for (int a = 0; a < 3; ++a) {
        const double margin = periodic[a] ? 0.0 : r;
        if (len[a] <= 2.0 * margin)
          throw InputError(fmt::format("pack: region is {:.4g} m along {}, too thin for a ball of radius {:.4g} m",
                                       len[a], "xyz"[a], r));
        x[a] = rng.uniform(s.lo[a] + margin, s.hi[a] - margin);
      }
      if (s.cylinder) {
        // Uniform in the disc of radius R_c − r by rejection from its bounding square.
        const double rc = s.cylinder_radius - r;
        if (rc <= 0.0)
          throw InputError(fmt::format("pack: cylinder radius {:.4g} m is too small for a ball of radius {:.4g} m",
                                       s.cylinder_radius, r));
        do {
          x.x = rng.uniform(s.axis_x - rc, s.axis_x + rc);
          x.y = rng.uniform(s.axis_y - rc, s.axis_y + rc);
        } while ((x.x - s.axis_x) * (x.x - s.axis_x) + (x.y - s.axis_y) * (x.y - s.axis_y) > rc * rc);
      }
      ok = true;
      const long cx = cell_of(x, 0), cy = cell_of(x, 1), cz = cell_of(x, 2);
      for (long dz = -1; dz <= 1 && ok; ++dz)
        for (long dy = -1; dy <= 1 && ok; ++dy)
          for (long dx = -1; dx <= 1 && ok; ++dx) {
            long c[3] = {cx + dx, cy + dy, cz + dz};
            bool skip = false;
            for (int a = 0; a < 3; ++a) {
              if (c[a] < 0 || c[a] >= n[a]) {
                if (!periodic[a])
                  skip = true;
                else
                  c[a] = (c[a] + n[a]) % n[a];
              }
            }
            if (skip) continue;
            auto it = grid.find(key(c[0], c[1], c[2]));
            if (it == grid.end()) continue;
            for (std::uint32_t j : it->second) {
              Vec3 d = placed[j] - x;
              sim.domain.minimum_image(d);
              const double sum = placed_r[j] + r;
              if (norm2(d) < sum * sum) {
                ok = false;
                break;
              }
            }
          }
    }
    if (!ok)
      throw InputError(fmt::format(
          "pack: placed only {} of {} balls after {} attempts for the next one; the requested {} cannot be "
          "reached by random insertion at radius_scale = {}{} (lower the count or porosity target, or insert at a "
          "smaller radius_scale and use an 'expand' stage)",
          k, radii.size(), s.max_attempts,
          s.count > 0 ? fmt::format("count = {}", s.count) : fmt::format("target_porosity = {}", s.target_porosity),
          s.radius_scale,
          near.empty() ? std::string()
                       : fmt::format(" beside the {} balls of earlier stages in or next to the region", near.size())));
    grid[key(cell_of(x, 0), cell_of(x, 1), cell_of(x, 2))].push_back(static_cast<std::uint32_t>(placed.size()));
    placed.push_back(x);
    placed_r.push_back(r);
  }
  for (std::size_t k = first_new; k < placed.size(); ++k) {
    ParticleInit p;
    p.position = placed[k];
    p.radius = placed_r[k];
    p.density = s.density;
    p.friction = s.friction;
    sim.particles.add(p, sim.integration.density_scale);
  }
  sim.request_rebuild();
  sim.dt = 0.0;
  return placed.size() - first_new;
}

void scale_radii(Simulation& sim, double ratio) {
  double rmax = 0.0;
  for (double r : sim.particles.radius) rmax = std::max(rmax, r);
  sim.note_radius_growth(rmax * (ratio - 1.0));
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    sim.particles.radius[i] *= ratio;
    sim.particles.update_mass(i, sim.integration.density_scale);
  }
}

void expand_radii(Simulation& sim, double factor, std::uint64_t cycles, std::uint64_t increments) {
  increments = std::clamp<std::uint64_t>(increments, 1, std::max<std::uint64_t>(cycles, 1));
  const double ratio = std::pow(factor, 1.0 / static_cast<double>(increments));
  for (std::uint64_t k = 0; k < increments; ++k) {
    scale_radii(sim, ratio);
    // Growth is tracked by the neighbour test (radius change since the last build). A linear time
    // step only lengthens as balls grow (m ∝ R³, K ∝ R); a Hertz spring stiffens with the overlaps
    // the increment creates (K_n ∝ √U_n), so the step is estimated again on the new overlaps.
    if (stiffens_with_overlap(sim.contact_law)) {
      sim.refresh_neighbors();
      sim.update_time_step();
    }
    const std::uint64_t begin = k * cycles / increments, end = (k + 1) * cycles / increments;
    sim.cycle(end - begin);
  }
}

}  // namespace dembreak
