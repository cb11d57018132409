#pragma once
// `dembreak bench`: particle-steps per second on a dense confined packing, or on the packing
// shared with the peer codes (LAMMPS, LIGGGHTS, YADE) under their common physical setup
// (docs/performance.md).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

namespace dembreak {

struct BenchOptions {
  std::uint64_t particles = 50'000;
  std::uint64_t steps = 1000;
  std::uint64_t warmup = 200;
  int threads = 0;
  std::uint64_t seed = 1;
  std::optional<std::filesystem::path> packing;
  /// Checkpoint of the dense packing: read when it exists, else written after the construction.
  std::optional<std::filesystem::path> dense_packing;
  double bonded_fraction = 0.0;  ///< fraction of contacts given a parallel bond before timing
  bool crushing = false;         ///< the crushing test every step (no grain strong enough to crush)
  /// The base case's mix on the dense packing: 30 % of the contacts bonded with Table 1 cement,
  /// μ = 1.5, the six walls servoing at the stresses they carry, crushing on with constant
  /// strengths that crush `production_crushed_fraction` of the grains at the start of the window
  /// (their repacking, stiffness halving and recovery passes included).
  bool production = false;
  double production_crushed_fraction = 0.02;
  bool quiet = false;
};

nlohmann::json run_benchmark(const BenchOptions& options);

/// `dembreak bench --write-packing FILE`: builds the peer comparison's periodic packing of
/// `options.particles` balls from `options.seed` (specimen/DensePacking.h) and writes it as FILE
/// (the text format `--packing` reads), FILE.lammps (a LAMMPS/LIGGGHTS data file of the same
/// values) and FILE.contacts (the overlapping pairs). Returns what it wrote and the packing's
/// solid fraction, coordination number and mean stress.
nlohmann::json write_peer_packing(const BenchOptions& options, const std::filesystem::path& path);

}  // namespace dembreak
