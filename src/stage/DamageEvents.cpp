#include "stage/DamageEvents.h"

namespace dembreak {

std::vector<breakout::BondBreakEvent> bond_break_events(const Simulation& sim) {
  std::vector<breakout::BondBreakEvent> out;
  out.reserve(sim.bonds.breaks.size());
  for (const BondBreak& e : sim.bonds.breaks)
    out.push_back({e.step, e.stage,
                   e.mode == BondState::broken_tension ? breakout::BreakMode::tension : breakout::BreakMode::shear,
                   e.point});
  return out;
}

std::vector<breakout::CrushEvent> crushing_events(const Simulation& sim) {
  // The crushing log (docs/model.md §6.1): each grain once, at its centroid when it crushed.
  std::vector<breakout::CrushEvent> out;
  out.reserve(sim.crushing.events.size());
  for (const CrushEvent& e : sim.crushing.events) out.push_back({e.step, e.stage, e.id, e.position});
  return out;
}

}  // namespace dembreak
