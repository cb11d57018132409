#pragma once
// Whole-specimen measures used by genesis (physics.md §5.1): contacts per ball, floater
// removal, the volume the walls enclose and the porosity in it.
#include <cstdint>
#include <vector>

#include "engine/Simulation.h"

namespace dembreak {

/// Ball–ball contacts with U_n > 0 (or bonded) plus ball–wall contacts with U_n > 0, per slot
/// (physics.md §5.1 step 5). With `gap_tolerance` = t > 0, pairs closer than a gap of
/// t × (smaller radius) count as well.
std::vector<std::uint32_t> contact_counts(Simulation& sim, double gap_tolerance = 0.0);
/// Deletes the balls with fewer than `min_contacts` contacts; with `cascade`, repeats until none
/// is left (deleting one can leave a neighbour short of contacts). Returns the number deleted.
std::size_t prune_floaters(Simulation& sim, std::uint32_t min_contacts, bool cascade, double gap_tolerance = 0.0);
/// Volume enclosed by the walls: a box of planes (periodic axes take the cell length) or a
/// cylinder with its platens; 0 if the container is not closed.
double container_volume(const Simulation& sim);
/// 1 − Σ (4/3)π R³ / V_container (overlaps are not subtracted); NaN without a container.
double specimen_porosity(const Simulation& sim);

}  // namespace dembreak
