#pragma once
// The drilling operations of docs/model.md §5.4 as operations of the model: the grains inside the
// hole, the stiffness of those grains scaled, a grain's bonds released, the grains deleted. They
// work on the model's parts (particles, contacts, bonds), not on Simulation, so that crushing,
// which runs inside the cycle below the engine, releases a crushed grain's bonds with the same
// operation (§6, `crush_breaks_bonds`); Simulation::remove_particles deletes grains with
// delete_grains between stashing the contact histories and rebuilding the contacts.
#include <cstdint>
#include <span>
#include <vector>

#include "bond/BondStore.h"
#include "contact/ContactLaw.h"
#include "contact/ContactStore.h"
#include "core/Domain.h"
#include "core/ParticleStore.h"
#include "region/Region.h"

namespace dembreak {

/// 1 for each grain whose centre lies inside the vertical hole of radius `radius` about `axis`,
/// else 0.
std::vector<std::uint8_t> grains_in_hole(const ParticleStore& particles, const VerticalAxis& axis, double radius);

/// Scales the stiffness of the marked grains by `ratio` (docs/model.md §5.4): their ball factors,
/// the stored shear force of each of their contacts by the law's K_s(new)/K_s(old) at its overlap,
/// and the stiffness and stored forces and moments of each of their bonds.
void scale_grain_stiffness(ParticleStore& particles, ContactStore& contacts, BondStore& bonds, const Domain& domain,
                           const ContactLaw& law, std::span<const std::uint8_t> grains, double ratio);

/// Releases the bonds of the marked grains' contacts: state `removed` (not cracks, §2.5), and the
/// contacts unbonded.
void release_grain_bonds(ContactStore& contacts, BondStore& bonds, std::span<const std::uint8_t> grains);

/// Deletes the marked grains from the particle store; their intact bonds become `removed`, not
/// broken (§2.5: no crack event). The contacts still name the old slots: the caller rebuilds them
/// (Simulation::remove_particles).
void delete_grains(ParticleStore& particles, BondStore& bonds, std::span<const std::uint8_t> grains);

}  // namespace dembreak
