#include "app/DamageEvents.h"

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

std::vector<breakout::CrushEvent> crushing_events(const Simulation&) {
  // The grain-crushing branch replaces this with its log: {step, stage, particle id, centroid}.
  return {};
}

}  // namespace dembreak
