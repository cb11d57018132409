#pragma once
// Ball–ball contact candidates with their history. Slots (a, b) index the ParticleStore and are
// rebuilt with the neighbour list; the history (shear force, slip state) is carried across
// rebuilds and particle re-orderings by the pair's particle ids.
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

/// History of a ball–wall contact (`WallContact`). The wall normal is fixed, so `normal` is
/// always the current one.
struct ContactHistory {
  Vec3 shear_force{};  ///< F_s, force on B (docs/model.md §0.3), ⊥ normal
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
  // History that must survive neighbour rebuilds, one array per field so that the force loop
  // streams them (and vectorises). No normal is stored: the shear force is rotated into the new
  // contact plane by projection (rotate_shear_into_plane, ShearRotation.h).
  std::vector<Vec3> shear_force;     ///< F_s, force on B (docs/model.md §0.3), ⊥ the last normal
  std::vector<std::uint8_t> state;   ///< ContactState bits; open ⇒ shear_force = 0
  std::vector<std::int32_t> bond;  ///< index into BondStore::bonds of an intact bond, or −1
  // The force loop runs over blocks of `force_block` consecutive slots (spatially compact after
  // Morton sorting), one thread per block. A block visits its owner slots p in order: the
  // contacts of p (the pair's lower slot) are [owner_offset[p], owner_offset[p+1]). A contact
  // whose other ball is in the same block adds to that ball directly; one that crosses blocks
  // writes the other ball's force and moment to its entry of the cross-block lists, which are
  // summed per ball afterwards. Every sum has a fixed order, independent of the thread count,
  // and no atomics are needed.
  static constexpr std::uint32_t force_block = 2048;
  std::vector<Vec3> force_on_b;  ///< F, the force A exerts on B (every contact, for diagnostics)
  std::vector<std::uint32_t> owner_offset;

  /// Cross-block contributions to non-owner balls (CSR by ball): entries [offset[p], offset[p+1])
  /// hold the force and moment on ball p from its cross-block contacts, in increasing contact
  /// order; cross_slot[c] is contact c's entry (cross-block contacts only). Written by the force
  /// loop, read sequentially by the gather.
  std::vector<std::uint32_t> incidence_offset;
  std::vector<std::uint32_t> cross_slot;
  std::vector<Vec3> cross_force, cross_torque;

  static bool crosses_blocks(std::uint32_t i, std::uint32_t j) { return i / force_block != j / force_block; }

  std::size_t size() const { return a.size(); }

  /// Whether the force loop's layout (owner_offset, incidence_offset, cross_slot and the cross
  /// lists' sizes) is the one install_pairs builds from a and b for particle_count balls. A loaded
  /// checkpoint is checked with it: the loops index with these arrays unchecked.
  bool layout_consistent(std::size_t particle_count) const;

  /// One contact's history, as stashed across rebuilds.
  struct History {
    Vec3 shear_force{};
    std::uint8_t state = 0;
  };

  /// Saves the history of every touching contact under its id key (call before re-slotting).
  void stash_history(std::span<const std::uint64_t> id);
  /// Installs new candidate pairs (grouped by their lower slot, ascending, as the neighbour
  /// search returns them); restores the stashed history of pairs that persist.
  void install_pairs(std::vector<std::pair<std::uint32_t, std::uint32_t>>&& pairs, std::span<const std::uint64_t> id,
                     std::size_t particle_count);

  /// Number of touching contacts (linear part active).
  std::size_t touching_count() const;

 private:
  std::vector<std::pair<std::uint64_t, History>> stash_;
};

}  // namespace dembreak
