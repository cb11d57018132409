#pragma once
// The damage a run has logged, as the plain event lists of the breakout analysis (docs/model.md §9):
// bond failures from the crack log (§2.5) and grain crushing events (§6).
#include <vector>

#include "breakout/BreakoutAnalysis.h"
#include "engine/Simulation.h"

namespace dembreak {

/// Every bond failure of the crack log, in log order.
std::vector<breakout::BondBreakEvent> bond_break_events(const Simulation& sim);

/// Every grain crushed so far, from the crushing log (docs/model.md §6.1): the single place
/// crushing enters the breakout and VTK outputs.
std::vector<breakout::CrushEvent> crushing_events(const Simulation& sim);

}  // namespace dembreak
