#pragma once
// Ball–ball contact candidates with their history. Slots (a, b) index the ParticleStore and are
// rebuilt with the neighbour list; the history (shear force, previous normal, slip state) is
// carried across rebuilds and particle re-orderings by the pair's particle ids.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/Vec3.h"

namespace dembreak {

enum class ContactState : std::uint8_t {
  open = 0,
  touching = 1 << 0,
  sliding = 1 << 1,
};
constexpr std::uint8_t bits(ContactState s) { return static_cast<std::uint8_t>(s); }

/// Per-contact history that must survive neighbour rebuilds.
struct ContactHistory {
  Vec3 shear_force{};  ///< F_s, force on B (physics.md §0.3), ⊥ normal
  Vec3 normal{};       ///< unit normal of the last step, for the rotation of F_s
  std::uint8_t state = 0;
};

/// Key of a pair of particle ids, lower id first (ids must fit in 32 bits).
constexpr std::uint64_t pair_key(std::uint64_t id_a, std::uint64_t id_b) {
  return id_a < id_b ? (id_a << 32) | id_b : (id_b << 32) | id_a;
}

class ContactStore {
 public:
  // Candidate pairs: id[a[c]] < id[b[c]] always, so A/B roles are deterministic.
  std::vector<std::uint32_t> a, b;
  std::vector<ContactHistory> history;
  std::vector<std::int32_t> bond;  ///< index into BondStore::bonds of an intact bond, or −1
  // The force loop runs over particles: the contacts of "owner" slot p (the lower slot of the
  // pair) are [owner_offset[p], owner_offset[p+1]) and their owner-side force is summed in
  // place. The other side's share is written here and gathered per particle in a fixed order,
  // so no atomics are needed and the sums do not depend on the thread count.
  std::vector<Vec3> force_on_b;    ///< F, the force A exerts on B
  std::vector<Vec3> torque_other;  ///< moment on the non-owner ball (the higher slot)
  std::vector<std::uint32_t> owner_offset;

  /// Non-owner incidence (CSR): entries [offset[p], offset[p+1]) are (contact << 1) | is_b.
  std::vector<std::uint32_t> incidence_offset;
  std::vector<std::uint32_t> incidence;

  std::size_t size() const { return a.size(); }

  /// Saves the history of every touching contact under its id key (call before re-slotting).
  void stash_history(std::span<const std::uint64_t> id);
  /// Installs new candidate pairs (grouped by their lower slot, ascending, as the neighbour
  /// search returns them); restores the stashed history of pairs that persist.
  void install_pairs(std::vector<std::pair<std::uint32_t, std::uint32_t>>&& pairs,
                     std::span<const std::uint64_t> id, std::size_t particle_count);

  /// Number of touching contacts (linear part active).
  std::size_t touching_count() const;

 private:
  std::vector<std::pair<std::uint64_t, ContactHistory>> stash_;
};

}  // namespace dembreak
