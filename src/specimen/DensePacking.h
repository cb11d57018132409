#pragma once
// The benchmark specimen: a dense, walled, frictional random packing at rest.
#include <cstdint>

#include "engine/Simulation.h"

namespace dembreak {

/// Dense confined packing: radii U(0.4, 1.3) mm, ρ = 2650, E_c = 7 GPa (pfc4), μ = 0.5, inserted
/// at half size in a walled cube sized for porosity 0.38, then expanded and settled.
void build_dense_packing(Simulation& sim, std::uint64_t particles, std::uint64_t seed);

/// The peer comparison's packing (docs/performance.md, "Peers"): a periodic cube of `particles`
/// frictionless spheres, radii U(0.4, 1.3) mm, inserted at half size and grown to solid fraction
/// 0.661 under the peers' linear contact (k_n = 8.5e5 N/m, k_s = 0.3 k_n), then settled and
/// brought to rest. The jammed state the peer codes (LAMMPS, LIGGGHTS) read from a data file.
void build_periodic_packing(Simulation& sim, std::uint64_t particles, std::uint64_t seed);

}  // namespace dembreak
