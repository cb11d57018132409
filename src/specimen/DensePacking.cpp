#include "specimen/DensePacking.h"

#include <cmath>
#include <numbers>

#include "core/Random.h"
#include "specimen/RandomPacking.h"

namespace dembreak {

namespace {

constexpr double radius_min = 0.4e-3, radius_max = 1.3e-3;

/// Frictionless balls of radii U(0.4, 1.3) mm inserted at half size into a cube [0, L]³ that
/// holds them at `solid_fraction` once grown to full size: L³ = N⟨V⟩/fraction, with the mean
/// volume of a uniform radius ⟨V⟩ = 4/3 π (R_max⁴ − R_min⁴)/(4 (R_max − R_min)). Returns L.
double insert_half_size(Simulation& sim, std::uint64_t particles, std::uint64_t seed, double solid_fraction,
                        bool periodic) {
  const double mean_volume = (4.0 / 3.0) * std::numbers::pi * (std::pow(radius_max, 4) - std::pow(radius_min, 4)) /
                             (4.0 * (radius_max - radius_min));
  const double side = std::cbrt(static_cast<double>(particles) * mean_volume / solid_fraction);
  sim.domain.lo = {0, 0, 0};
  sim.domain.hi = {side, side, side};
  if (periodic) {
    sim.domain.periodic = {true, true, true};
    sim.domain.initial_length = sim.domain.hi;
  } else {
    sim.add_box_walls();
  }
  sim.integration.local_damping = 0.7;
  PackSettings p;
  p.lo = sim.domain.lo;
  p.hi = sim.domain.hi;
  p.radius_min = radius_min;
  p.radius_max = radius_max;
  p.radius_scale = 0.5;
  p.count = particles;
  p.density = 2650.0;
  p.friction = 0.0;
  Random rng(seed);
  pack_random(sim, p, rng);
  return side;
}

}  // namespace

/// Dense confined packing: radii U(0.4, 1.3) mm, ρ = 2650, E_c = 7 GPa (pfc4), μ = 0.5, inserted
/// at half size in a walled cube sized for porosity 0.38, then expanded and settled.
void build_dense_packing(Simulation& sim, std::uint64_t particles, std::uint64_t seed) {
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 7e9;
  sim.contact_law.linear.kn_over_ks = 5.0;
  insert_half_size(sim, particles, seed, 1.0 - 0.38, false);
  expand_radii(sim, 2.0, 3000, 3000);
  sim.cycle(1000);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) sim.particles.friction[i] = 0.5;
  sim.cycle(1000);
  // Rattlers keep their speed under local damping (no force, no damping); calm them so the timed
  // window measures a packing at rest, as the peers' jammed start state is.
  for (auto& v : sim.particles.velocity) v = Vec3{};
  for (auto& w : sim.particles.angular_velocity) w = Vec3{};
}

void build_periodic_packing(Simulation& sim, std::uint64_t particles, std::uint64_t seed) {
  constexpr double solid_fraction = 0.661;
  sim.contact_law.linear.convention = StiffnessConvention::constant;
  sim.contact_law.linear.kn = 8.5e5;
  sim.contact_law.linear.ks = 0.3 * 8.5e5;
  sim.neighbor.skin = 2e-4;
  const double side = insert_half_size(sim, particles, seed, solid_fraction, true);
  // The drawn radii miss the mean volume by sampling scatter; grow them to the solid fraction
  // itself, V_s = Σ 4/3 π R³ = 0.661 L³.
  double solid = 0.0;
  for (const double r : sim.particles.radius) solid += (4.0 / 3.0) * std::numbers::pi * r * r * r;
  const double factor = std::cbrt(solid_fraction * side * side * side / solid);
  expand_radii(sim, factor, 4000, 4000);
  sim.cycle(4000);
  for (auto& v : sim.particles.velocity) v = Vec3{};
  for (auto& w : sim.particles.angular_velocity) w = Vec3{};
}

}  // namespace dembreak
