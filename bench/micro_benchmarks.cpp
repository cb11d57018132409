// Google Benchmark micro-benchmarks: the linear contact kernel (one full force cycle on a dense
// packing), the neighbour build, and the crushing model's local column porosity from one lattice
// deposit (docs/model.md §6.4, §7.3).
#include <benchmark/benchmark.h>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "neighbor/NeighborGrid.h"
#include "region/ColumnPorosity.h"
#include "specimen/DensePacking.h"

using namespace dembreak;

namespace {
Simulation& dense_packing() {
  static Simulation sim = [] {
    Simulation s;
    build_dense_packing(s, 10'000, 7);
    return s;
  }();
  return sim;
}
}  // namespace

static void BM_Cycle(benchmark::State& state) {
  Simulation& sim = dense_packing();
  for (auto _ : state) sim.cycle_once();
  state.counters["particles"] = static_cast<double>(sim.particles.size());
  state.counters["contacts"] = static_cast<double>(sim.touching_contacts());
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(sim.particles.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Cycle)->Unit(benchmark::kMicrosecond);

static void BM_NeighborBuild(benchmark::State& state) {
  Simulation& sim = dense_packing();
  for (auto _ : state) {
    auto pairs = find_candidate_pairs(sim.particles.position, sim.particles.radius, sim.domain, sim.skin());
    benchmark::DoNotOptimize(pairs.data());
  }
  state.counters["particles"] = static_cast<double>(sim.particles.size());
}
BENCHMARK(BM_NeighborBuild)->Unit(benchmark::kMicrosecond);

static void BM_LinearContactKernel(benchmark::State& state) {
  LinearContact law;
  law.modulus = 7e9;
  Vec3 shear{1e-3, 2e-3, 0.0}, n_old{0, 0, 1}, n{0.001, 0, 1};
  n = n / norm(n);
  for (auto _ : state) {
    const ContactStiffness k = law.pair(0.8e-3, 1.1e-3, 1.0, 1.0);
    const bool s = update_shear_force(shear, n_old, n, true, Vec3{0, 0, 1e-9}, Vec3{1e-9, 0, 0}, k.ks, 10.0);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(shear);
  }
}
BENCHMARK(BM_LinearContactKernel);

// The recovery update's columns (R_loc = 3 mm, δ = 0.1 mm, as the base case) about every 50th ball,
// summed from one deposit of all balls on the lattice.
static void BM_ColumnPorosityLattice(benchmark::State& state) {
  Simulation& sim = dense_packing();
  std::vector<std::uint32_t> slots;
  for (std::uint32_t i = 0; i < sim.particles.size(); i += 50) slots.push_back(i);
  const double height = sim.domain.hi.z - sim.domain.lo.z;
  for (auto _ : state) {
    auto phi = local_column_porosity(sim.particles, sim.domain, height, slots, 3e-3, 1e-4, ColumnSum::lattice);
    benchmark::DoNotOptimize(phi.data());
  }
  state.counters["particles"] = static_cast<double>(sim.particles.size());
  state.counters["columns"] = static_cast<double>(slots.size());
}
BENCHMARK(BM_ColumnPorosityLattice)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
