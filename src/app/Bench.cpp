#include "app/Bench.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>

#include <sys/resource.h>
#include <unistd.h>

#include "checkpoint/Checkpoint.h"
#include "core/Error.h"
#include "core/Random.h"
#include "engine/Simulation.h"
#include "io/PackingFile.h"
#include "specimen/BondInstaller.h"
#include "specimen/DensePacking.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dembreak {

namespace {

/// The peer comparison's setup (docs/performance.md): periodic cell, constant kn = 8.5e5 N/m,
/// ks = 0.3 kn, μ = 0.5, Δt = 2e-7 s, skin 0.2 mm, z compressed at 5e-8 per step.
void build_peer_packing(Simulation& sim, const BenchOptions& o) {
  const PackingFile pf = read_packing(*o.packing);
  sim.domain.lo = {0, 0, 0};
  sim.domain.hi = pf.length;
  sim.domain.periodic = {true, true, true};
  sim.domain.initial_length = pf.length;
  sim.contact_law.linear.convention = StiffnessConvention::constant;
  sim.contact_law.linear.kn = 8.5e5;
  sim.contact_law.linear.ks = 0.3 * 8.5e5;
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

nlohmann::json write_peer_packing(const BenchOptions& o, const std::filesystem::path& path) {
  Simulation sim;
  const auto t0 = std::chrono::steady_clock::now();
  build_periodic_packing(sim, o.particles, o.seed);
  const Vec3 length = sim.domain.hi - sim.domain.lo;
  PackingFile pf;
  pf.length = length;
  pf.position.reserve(sim.particles.size());
  for (std::size_t i = 0; i < sim.particles.size(); ++i) {
    Vec3 x = sim.particles.position[i] - sim.domain.lo;
    x.x -= length.x * std::floor(x.x / length.x);
    x.y -= length.y * std::floor(x.y / length.y);
    x.z -= length.z * std::floor(x.z / length.z);
    pf.position.push_back(x);
  }
  pf.radius = sim.particles.radius;
  // Overlapping pairs, by geometry (the minimum image), and the mean stress of the cell,
  // p = Σ_c F_c · l_c / (3V) over the contacts (docs/model.md §7.1).
  std::vector<std::pair<std::size_t, std::size_t>> overlapping;
  double virial = 0.0;
  const ContactStore& cs = sim.contacts;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    const std::size_t a = cs.a[c], b = cs.b[c];
    Vec3 l = sim.particles.position[b] - sim.particles.position[a];
    sim.domain.minimum_image(l);
    if (norm(l) >= sim.particles.radius[a] + sim.particles.radius[b]) continue;
    overlapping.emplace_back(std::min(a, b), std::max(a, b));
    virial += dot(cs.force_on_b[c], l);
  }
  std::sort(overlapping.begin(), overlapping.end());
  const double volume = length.x * length.y * length.z;
  double solid = 0.0;
  for (const double r : pf.radius) solid += (4.0 / 3.0) * std::numbers::pi * r * r * r;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::filesystem::path data = path, contacts = path;
  data += ".lammps";
  contacts += ".contacts";
  write_packing(path, pf);
  write_lammps_data(data, pf, 2650.0);
  write_index_pairs(contacts, overlapping);
  const double n = static_cast<double>(pf.position.size());
  return {{"packing", path.string()},
          {"lammps_data", data.string()},
          {"overlapping_pairs_file", contacts.string()},
          {"particles", pf.position.size()},
          {"seed", o.seed},
          {"cell_length_m", length.x},
          {"solid_fraction", solid / volume},
          {"overlapping_pairs", overlapping.size()},
          {"contacts_per_particle", 2.0 * static_cast<double>(overlapping.size()) / n},
          {"mean_stress_Pa", virial / (3.0 * volume)},
          {"seconds", seconds}};
}

namespace {

/// The process's resident memory now (/proc/self/statm; 0 where it cannot be read): the model,
/// its neighbour lists and the program, what a run of this size needs.
std::uint64_t resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  if (!(statm >> size >> resident)) return 0;
  return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

/// The largest resident memory so far (the packing's construction included).
std::uint64_t peak_resident_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // kB on Linux
}

/// The dense packing of `o.particles` balls from `o.seed`: read from the checkpoint
/// `o.dense_packing` when that file exists (and was written for the same N and seed), else built
/// and, with the option, written there, so that repeated runs at a large N skip the construction
/// (18 min at a million balls). Returns whether it was read.
bool dense_packing(Simulation& sim, const BenchOptions& o) {
  constexpr std::string_view prefix = "dembreak bench dense packing: ";
  const std::string tag = fmt::format("{}particles = {}, seed = {}", prefix, o.particles, o.seed);
  if (o.dense_packing && std::filesystem::exists(*o.dense_packing)) {
    RunPosition pos;
    read_checkpoint(*o.dense_packing, sim, pos);
    if (pos.resolved_scenario != tag) {
      const bool from_bench = pos.resolved_scenario.starts_with(prefix);
      throw InputError("--dense-packing " + o.dense_packing->string() + ": the file holds " +
                       (from_bench ? "the packing of " + pos.resolved_scenario.substr(prefix.size())
                                   : std::string("another model")) +
                       ", not that of particles = " + std::to_string(o.particles) + ", seed = " +
                       std::to_string(o.seed) + "; remove it or give another file");
    }
    return true;
  }
  build_dense_packing(sim, o.particles, o.seed);
  if (o.dense_packing) {
    RunPosition pos;
    pos.resolved_scenario = tag;
    write_checkpoint(*o.dense_packing, sim, pos);
  }
  return false;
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
  bool packing_read = false;
  if (o.packing)
    build_peer_packing(sim, o);
  else
    packing_read = dense_packing(sim, o);
  const double bonded_fraction = o.production ? 0.3 : o.bonded_fraction;
  if (o.production)
    for (std::size_t i = 0; i < sim.particles.size(); ++i) sim.particles.friction[i] = 1.5;  // Table 1
  if (bonded_fraction > 0.0) {
    // Table 1 cement (docs/model.md §2.6): Ē_c = 20 GPa, σ̄_c = 400 MPa, τ̄_c = 900 MPa, λ̄ ~ U(0, 1].
    BondSettings b;
    b.fraction = bonded_fraction;
    // On the peers' packing the springs are ~24× softer (kn = 8.5e5 N/m at Δt = 2e-7 s); a
    // cement of 2 GPa gives bond springs k̄_n Ā of the same order, so the peers' Δt stays stable.
    b.cement_modulus = o.packing ? 2e9 : 20e9;
    b.tensile_strength = Distribution::constant(400e6);
    b.cohesion = Distribution::constant(900e6);
    Random rng(o.seed + 1);
    install_bonds(sim, b, rng);
    sim.update_time_step();
  }
  if (o.production) {
    // The six walls hold the stresses they carry (servo, docs/model.md §4.4).
    for (std::size_t w = 0; w < sim.walls.size(); ++w) sim.walls[w].servo.start_ramp(sim.wall_stress(w), sim.wall_stress(w), 0);
  }
  sim.cycle(o.warmup);
  if (o.production) {
    // A constant strength at the (1 − f) quantile of the grains' current σ_ch = F_max/D²: a
    // fraction f crushes at once and recovers through the timed window, as the base case's few
    // per cent do (docs/breakout.md); the others stay intact unless the load moves onto them.
    std::vector<double> f_max(sim.particles.size(), 0.0);
    const ContactStore& cs = sim.contacts;
    for (std::size_t c = 0; c < cs.size(); ++c) {
      // The normal part of F (linear + bond, on B), compression positive (docs/model.md §0.3).
      const Vec3 d = sim.particles.position[cs.b[c]] - sim.particles.position[cs.a[c]];
      const double fn = dot(cs.force_on_b[c], d) / norm(d);
      f_max[cs.a[c]] = std::max(f_max[cs.a[c]], fn);
      f_max[cs.b[c]] = std::max(f_max[cs.b[c]], fn);
    }
    std::vector<double> sigma(f_max.size());
    for (std::size_t i = 0; i < f_max.size(); ++i)
      sigma[i] = f_max[i] / (4.0 * sim.particles.radius[i] * sim.particles.radius[i]);
    std::vector<double> sorted = sigma;
    const auto k = static_cast<std::ptrdiff_t>((1.0 - o.production_crushed_fraction) * static_cast<double>(sorted.size()));
    std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
    auto& cr = sim.crushing.settings;
    cr.enabled = true;
    cr.distribution = CrushStrengthDistribution::constant;
    cr.mean_strength = sorted[static_cast<std::size_t>(k)];
    cr.crushed_radius_factor = 0.90;
    cr.recovery = CrushRecovery::relative;
    sim.crushing.assign_strengths(sim.particles);
  } else if (o.crushing) {
    // The test of docs/model.md §6.1 every step, with strengths far above the packing's ~130 MPa so
    // that no grain crushes: the timing shows the cost of the test itself.
    sim.crushing.settings.enabled = true;
    sim.crushing.settings.distribution = CrushStrengthDistribution::constant;
    sim.crushing.settings.mean_strength = 1e15;
    sim.crushing.assign_strengths(sim.particles);
  }
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();

  const std::uint64_t rebuilds0 = sim.counters.rebuilds;
  const CycleCounters c0 = sim.counters;
  const std::size_t contacts0 = sim.touching_contacts();
  const auto t0 = std::chrono::steady_clock::now();
  sim.cycle(o.steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t contacts1 = sim.touching_contacts();
  const std::uint64_t resident = resident_bytes();
  const double contacts = 0.5 * static_cast<double>(contacts0 + contacts1);
  const double n = static_cast<double>(sim.particles.size());
  const double steps = static_cast<double>(o.steps);
  const CycleCounters& c1 = sim.counters;
  const nlohmann::json profile{
      {"neighbor", c1.neighbor_s - c0.neighbor_s},          {"ball_forces", c1.ball_forces_s - c0.ball_forces_s},
      {"wall_forces", c1.wall_forces_s - c0.wall_forces_s}, {"gather", c1.gather_s - c0.gather_s},
      {"integrate", c1.integrate_s - c0.integrate_s},       {"timestep", c1.timestep_s - c0.timestep_s},
      {"crushing", c1.crushing_s - c0.crushing_s}};
  return {
      {"benchmark", o.packing ? "packing" : o.production ? "production" : "dense"},
      {"profile_seconds", profile},
      {"packing", o.packing ? o.packing->string() : ""},
      {"threads", threads},
      {"particles", sim.particles.size()},
      {"contacts", contacts},
      {"contacts_per_particle", 2.0 * contacts / n},
      {"candidate_pairs", sim.contacts.size()},
      {"steps", o.steps},
      {"seconds", seconds},
      {"setup_seconds", setup_s},
      {"dense_packing", o.dense_packing ? o.dense_packing->string() : ""},
      {"dense_packing_read", packing_read},
      {"neighbor_rebuilds", sim.counters.rebuilds - rebuilds0},
      {"kinetic_energy_J", sim.kinetic_energy()},  // the end state, to compare runs bit for bit
      {"bonded_fraction", bonded_fraction},
      {"bonds_intact", sim.bonds.intact_count()},
      {"crushing", o.crushing || o.production},
      {"crushed", sim.crushing.events.size()},
      {"timestep_s", sim.dt},
      {"particle_steps_per_s", n * steps / seconds},
      {"contact_steps_per_s", contacts * steps / seconds},
      {"ns_per_contact_step_per_thread", seconds * threads * 1e9 / (contacts * steps)},
      {"resident_bytes", resident},
      {"resident_bytes_per_particle", static_cast<double>(resident) / n},
      {"peak_resident_bytes", peak_resident_bytes()},
  };
}

}  // namespace dembreak
