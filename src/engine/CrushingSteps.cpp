// The crushing model's steps on the whole model (docs/model.md §6). Simulation::cycle_once calls
// CrushingModel::check and update_recovery with *this; here the model hands its parts to the
// steps of src/crushing/, which see no Simulation. These two go, with the named exception of
// ARCHITECTURE.md's layering, once Simulation.cpp builds the CrushingTarget itself.
#include "crushing/CrushingModel.h"
#include "engine/Simulation.h"

namespace dembreak {

namespace {

CrushingTarget crushing_target(Simulation& sim) {
  return {sim.particles, sim.contacts, sim.bonds, sim.walls, sim.domain, sim.step, sim.time, sim.stage_index};
}

}  // namespace

void CrushingModel::check(Simulation& sim) { check(crushing_target(sim)); }

bool CrushingModel::update_recovery(Simulation& sim) { return update_recovery(crushing_target(sim)); }

}  // namespace dembreak
