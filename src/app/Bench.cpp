#include "app/Bench.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "bond/BondInstaller.h"
#include "core/Random.h"
#include "engine/Simulation.h"
#include "io/PackingFile.h"
#include "specimen/RandomPacking.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dembreak {

namespace {

void add_box(Simulation& sim) {
  static const char* names[3][2] = {{"xmin", "xmax"}, {"ymin", "ymax"}, {"zmin", "zmax"}};
  for (int k = 0; k < 3; ++k) {
    Vec3 n{};
    n[k] = 1.0;
    sim.walls.emplace_back(names[k][0], sim.domain.lo, n);
    sim.walls.emplace_back(names[k][1], sim.domain.hi, -n);
  }
}

/// Dense confined packing: radii U(0.4, 1.3) mm, ρ = 2650, E_c = 7 GPa (pfc4), μ = 0.5, inserted
/// at half size in a walled cube sized for porosity 0.38, then expanded and settled.
void build_dense(Simulation& sim, const BenchOptions& o) {
  constexpr double rmin = 0.4e-3, rmax = 1.3e-3, porosity = 0.38;
  const double mean_volume = (4.0 / 3.0) * 3.141592653589793 * (std::pow(rmax, 4) - std::pow(rmin, 4)) /
                             (4.0 * (rmax - rmin));
  const double side = std::cbrt(static_cast<double>(o.particles) * mean_volume / (1.0 - porosity));
  sim.domain.lo = {0, 0, 0};
  sim.domain.hi = {side, side, side};
  add_box(sim);
  sim.contact_law.convention = StiffnessConvention::pfc4;
  sim.contact_law.modulus = 7e9;
  sim.contact_law.kn_over_ks = 5.0;
  sim.integration.local_damping = 0.7;
  PackSettings p;
  p.lo = sim.domain.lo;
  p.hi = sim.domain.hi;
  p.radius_min = rmin;
  p.radius_max = rmax;
  p.radius_scale = 0.5;
  p.count = o.particles;
  p.density = 2650.0;
  p.friction = 0.0;
  Random rng(o.seed);
  pack_random(sim, p, rng);
  expand_radii(sim, 2.0, 3000, 3000);
  sim.cycle(1000);
  for (std::size_t i = 0; i < sim.particles.size(); ++i) sim.particles.friction[i] = 0.5;
  sim.cycle(1000);
  // Rattlers keep their speed under local damping (no force, no damping); calm them so the timed
  // window measures a packing at rest, as the peers' jammed start state is.
  for (auto& v : sim.particles.velocity) v = Vec3{};
  for (auto& w : sim.particles.angular_velocity) w = Vec3{};
}

/// The peers' setup (../shared/peers/README.md): periodic cell, constant kn = 8.5e5 N/m,
/// ks = 0.3 kn, μ = 0.5, Δt = 2e-7 s, skin 0.2 mm, z compressed at 5e-8 per step.
void build_peer_packing(Simulation& sim, const BenchOptions& o) {
  const PackingFile pf = read_packing(*o.packing);
  sim.domain.lo = {0, 0, 0};
  sim.domain.hi = pf.length;
  sim.domain.periodic = {true, true, true};
  sim.domain.initial_length = pf.length;
  sim.contact_law.convention = StiffnessConvention::constant;
  sim.contact_law.kn = 8.5e5;
  sim.contact_law.ks = 0.3 * 8.5e5;
  sim.integration.local_damping = 0.2;
  sim.integration.fixed_timestep = 2e-7;
  sim.neighbor.skin = 2e-4;
  for (std::size_t i = 0; i < pf.position.size(); ++i) {
    ParticleInit p;
    p.position = pf.position[i];
    p.radius = pf.radius[i];
    p.density = 2650.0;
    p.friction = 0.5;
    sim.particles.add(p);
  }
  sim.domain.compression_rate = {0.0, 0.0, 5e-8 / 2e-7};
}

}  // namespace

nlohmann::json run_benchmark(const BenchOptions& o) {
#ifdef _OPENMP
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const int threads = omp_get_max_threads();
#else
  const int threads = 1;
#endif
  Simulation sim;
  const auto t_setup = std::chrono::steady_clock::now();
  if (o.packing) build_peer_packing(sim, o);
  else build_dense(sim, o);
  if (o.bonded_fraction > 0.0) {
    // Table 1 cement (physics.md §2.6): Ē_c = 20 GPa, σ̄_c = 400 MPa, τ̄_c = 900 MPa, λ̄ ~ U(0, 1].
    BondSettings b;
    b.fraction = o.bonded_fraction;
    // On the peers' packing the springs are ~24× softer (kn = 8.5e5 N/m at Δt = 2e-7 s); a
    // cement of 2 GPa gives bond springs k̄_n Ā of the same order, so the peers' Δt stays stable.
    b.cement_modulus = o.packing ? 2e9 : 20e9;
    b.tensile_strength = Distribution::constant(400e6);
    b.cohesion = Distribution::constant(900e6);
    Random rng(o.seed + 1);
    install_bonds(sim, b, rng);
    sim.update_time_step();
  }
  sim.cycle(o.warmup);
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();

  const std::uint64_t rebuilds0 = sim.counters.rebuilds;
  const std::size_t contacts0 = sim.touching_contacts();
  const auto t0 = std::chrono::steady_clock::now();
  sim.cycle(o.steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t contacts1 = sim.touching_contacts();
  const double contacts = 0.5 * static_cast<double>(contacts0 + contacts1);
  const double n = static_cast<double>(sim.particles.size());
  const double steps = static_cast<double>(o.steps);
  return {
      {"benchmark", o.packing ? "packing" : "dense"},
      {"packing", o.packing ? o.packing->string() : ""},
      {"threads", threads},
      {"particles", sim.particles.size()},
      {"contacts", contacts},
      {"contacts_per_particle", 2.0 * contacts / n},
      {"candidate_pairs", sim.contacts.size()},
      {"steps", o.steps},
      {"seconds", seconds},
      {"setup_seconds", setup_s},
      {"neighbor_rebuilds", sim.counters.rebuilds - rebuilds0},
      {"bonded_fraction", o.bonded_fraction},
      {"bonds_intact", sim.bonds.intact_count()},
      {"timestep_s", sim.dt},
      {"particle_steps_per_s", n * steps / seconds},
      {"contact_steps_per_s", contacts * steps / seconds},
      {"ns_per_contact_step_per_thread", seconds * threads * 1e9 / (contacts * steps)},
  };
}

}  // namespace dembreak
