// Google Benchmark micro-benchmarks: the linear contact kernel (one full force cycle on a dense
// packing) and the neighbour build.
#include <benchmark/benchmark.h>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "neighbor/NeighborGrid.h"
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

BENCHMARK_MAIN();
