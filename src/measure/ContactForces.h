#pragma once
// The forces of a model's contacts and bonds as the last cycle evaluated them, one record per
// touching or bonded contact and one per bond (docs/model.md §0.3, §1.1, §2.3): the force
// outputs (contacts and bonds CSV files, the VTK contact and bond pieces) read them here.
//
// Geometry (branch vector, normal, overlap, contact point) is that of the current positions, with
// the radii the contact laws see (crushed_radius_factor); forces are those of the last cycle,
// evaluated on the positions before its motion step (§3.3), so the two differ by that step.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "bond/ParallelBond.h"
#include "core/Vec3.h"

namespace dembreak {

class Simulation;

/// One touching (U_n > 0) or bonded contact. A is the ball of lower id, or the wall of a ball–wall
/// contact; B is the (other) ball; forces are those A exerts on B (docs/model.md §0.3).
struct ContactForceRecord {
  static constexpr std::size_t no_wall = std::numeric_limits<std::size_t>::max();
  std::uint64_t id_a = 0;      ///< ball A (ball–ball contacts)
  std::uint64_t id_b = 0;      ///< ball B
  std::size_t wall = no_wall;  ///< the wall that plays A (index into Simulation::walls), or no_wall
  Vec3 origin{};               ///< x_A, or the contact point at a wall
  Vec3 branch{};               ///< x_B − x_A (minimum image), or x_B − x_c at a wall
  Vec3 point{};                ///< contact point x_c
  Vec3 normal{};               ///< unit n from A to B (from the wall into the ball)
  double overlap = 0.0;        ///< U_n; negative: the gap of a bonded pair apart
  double normal_force = 0.0;   ///< F_n ≥ 0 of the contact law, compression positive (0 when apart)
  Vec3 normal_force_vector{};  ///< F_n along the normal it was evaluated with
  Vec3 shear_force{};          ///< F_s of the contact law
  Vec3 force{};                ///< the whole force on B: contact law plus bond (§2.3)
  bool sliding = false;        ///< at the Coulomb limit |F_s| = μ F_n (§1.1)
  bool bonded = false;         ///< an intact parallel bond acts in parallel
};

/// Ball–ball contacts in contact-list order, then each wall's contacts in wall order.
std::vector<ContactForceRecord> contact_forces(const Simulation& sim);

/// One parallel bond (docs/model.md §2), intact or not. A bond that is not intact exerts nothing
/// (§2.5): its forces, moments and stresses are zero (the crack log keeps its stresses at failure).
struct BondForceRecord {
  std::uint64_t id_a = 0, id_b = 0;
  BondState state = BondState::intact;
  double radius = 0.0;     ///< R̄
  bool located = false;    ///< both balls exist: origin, branch and point are set
  Vec3 origin{}, branch{}, point{};  ///< x_A, x_B − x_A (minimum image), x_c (§0.3)
  Vec3 normal{};           ///< n of the bond's last update
  double normal_force = 0.0;  ///< F̄_n, compression positive (F̄_n < 0 is tension, §0.2)
  Vec3 shear_force{};         ///< F̄_s
  Vec3 twisting_moment{};     ///< M̄_t n
  Vec3 bending_moment{};      ///< M̄_b
  double twisting = 0.0;      ///< M̄_t, the signed twisting moment about n
  double sigma_max = 0.0, tau_max = 0.0;  ///< §2.4, tension positive
  double tensile_strength = 0.0, shear_strength = 0.0;  ///< σ̄_c and τ̄_c at the bond's σ̄ (§2.4)
};

/// Every bond in BondStore order.
std::vector<BondForceRecord> bond_forces(const Simulation& sim);

}  // namespace dembreak
