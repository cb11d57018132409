#pragma once
// The state of one DEM model and its explicit cycle (docs/model.md §3.3): neighbour update,
// force–displacement laws, force gathering, law of motion, wall motion.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "bond/BondStore.h"
#include "contact/ContactLaw.h"
#include "contact/ContactStore.h"
#include "core/Domain.h"
#include "core/ParticleStore.h"
#include "crushing/CrushingModel.h"
#include "integrate/Leapfrog.h"
#include "io/CheckpointFormat.h"
#include "wall/Wall.h"

namespace dembreak {

class BinaryWriter;
class BinaryReader;

struct NeighborSettings {
  double skin = 0.0;                   ///< Verlet skin; 0 = automatic (0.5 R_min)
  std::uint64_t sort_interval = 2000;  ///< steps between spatial re-sorts (0 = never)
};

struct CycleCounters {
  std::uint64_t rebuilds = 0;
  std::uint64_t sorts = 0;
  // Wall-clock seconds spent in each phase of the cycle (for `bench`'s profile).
  double neighbor_s = 0.0, ball_forces_s = 0.0, wall_forces_s = 0.0, gather_s = 0.0, integrate_s = 0.0,
         timestep_s = 0.0, crushing_s = 0.0;
};

class Simulation {
 public:
  ParticleStore particles;
  ContactStore contacts;
  BondStore bonds;
  std::vector<Wall> walls;
  Domain domain;
  ContactLaw contact_law;
  IntegrationSettings integration;
  NeighborSettings neighbor;
  CrushingModel crushing;  ///< grain crushing (docs/model.md §6); off unless settings.enabled

  std::uint64_t step = 0;
  double time = 0.0;
  double dt = 0.0;
  CycleCounters counters;
  /// Name of each stage run so far; crack events refer to it by index.
  std::vector<std::string> stage_names{"setup"};
  std::uint32_t stage_index = 0;

  /// Runs n cycles. `every` (if given) is called after each cycle whose step is a multiple of
  /// `every_interval`; returning false stops early. Returns the cycles run.
  std::uint64_t cycle(std::uint64_t n, const std::function<bool()>& every = {}, std::uint64_t every_interval = 100);
  void cycle_once();

  /// Forces a neighbour rebuild before the next cycle (after radii, walls or particles change).
  void request_rebuild() { rebuild_requested_ = true; }
  /// Records that radii grew by up to `max_increase` since the last cycle, so the next cycle's
  /// staleness test sees it (positions moved by hand need request_rebuild()).
  void note_radius_growth(double max_increase) { max_move_since_rebuild_ += std::max(0.0, max_increase); }
  /// Rebuilds the candidate lists now if they are stale (for code that inspects them).
  void refresh_neighbors() {
    if (needs_rebuild()) rebuild(false);
  }
  /// Deletes the particles with remove[slot] != 0 with their contacts; their intact bonds become
  /// `removed` (not broken: no crack event).
  void remove_particles(std::span<const std::uint8_t> remove);
  void set_density_scale(double f);

  /// Δt_crit of docs/model.md §3.4 (without the safety factor).
  double critical_time_step() const;
  /// Sets dt from the critical estimate, or checks a user time step against it.
  void update_time_step();

  double skin() const;
  double kinetic_energy() const;
  /// Energy stored in the springs at the current positions: ½K_n U_n² of every overlapping pair,
  /// |F_s|²/2K_s of the stored shear forces, and the bond springs (F̄²/2k̄Ā, M̄²/2k̄I).
  double strain_energy() const;
  /// R_unb of docs/model.md §5.5, from the forces of the last cycle.
  double unbalanced_force_ratio() const;
  /// R_unb over the balls of `region` (one flag per slot): their mean unbalanced force over the
  /// mean force of the contacts (ball–ball and ball–wall) with an end among them. Far from a
  /// disturbance the whole-specimen mean hides it; this is the criterion near the hole.
  double unbalanced_force_ratio(const std::vector<std::uint8_t>& region) const;
  std::size_t touching_contacts() const;    ///< touching or bonded ball–ball pairs plus ball–wall contacts
  double wall_stress(std::size_t w) const;  ///< compression positive (docs/model.md §4.3)
  double wall_area(std::size_t w) const;
  /// Six planar walls xmin … zmax on the domain faces of the non-periodic axes, normals inward.
  void add_box_walls();
  std::size_t wall_index(const std::string& name) const;  ///< throws InputError if unknown
  /// Slot of each particle id (or UINT32_MAX), for code that addresses balls by id.
  std::vector<std::uint32_t> slot_of_id() const;
  /// Links intact bonds to the contact list now (call after adding bonds), so that the next
  /// time-step estimate already sees their springs.
  void attach_bonds() { rebuild(false); }

  /// Writes every field the next cycle depends on (checkpoints); load_state restores it, so
  /// that the restored model continues bit-identically. `format_version` below the current one
  /// leaves out the fields added since (for tests of the readers of older files).
  void save_state(BinaryWriter& out, std::uint32_t format_version = checkpoint_format_version) const;
  /// `format_version` is the checkpoint's: fields added in later versions take their defaults.
  void load_state(BinaryReader& in, std::uint32_t format_version);
  /// Smallest ball radius at the last neighbour build.
  double min_radius() const { return rmin_at_rebuild_; }

 private:
  template <class V, class S>
  friend void simulation_members(V& v, S& s);

  bool rebuild_requested_ = true;
  std::uint64_t last_sort_step_ = 0;
  std::vector<Vec3> ref_position_;
  std::vector<double> ref_radius_;
  std::vector<double> contact_radius_;  ///< scratch of contact_radii
  double affine_strain_since_rebuild_ = 0.0;
  double max_move_since_rebuild_ = 0.0;
  double skin_at_rebuild_ = 0.0;
  double rmax_at_rebuild_ = 0.0;
  double rmin_at_rebuild_ = 0.0;
  std::vector<std::vector<std::pair<std::uint64_t, WallContact>>> wall_stash_;
  std::vector<BondBreak> pending_breaks_;

  /// The radii the contact laws see: the ball radii, or radius × contact_radius_factor (in
  /// `scratch`) once a crushed grain's contact radius was reduced (crushed_radius_factor).
  const double* contact_radii(std::vector<double>& scratch) const;
  bool needs_rebuild() const;
  void stash_histories();
  void install_neighbors();
  void rebuild(bool resort);
  /// `contact_radius`: contact_radii of this cycle.
  void compute_ball_forces(const double* contact_radius);
  template <bool Periodic, bool Bonded, class Law>
  void compute_ball_forces_impl(const Law& law, const double* contact_radius);
  void compute_wall_forces(const double* contact_radius);
  template <class Law>
  void compute_wall_forces_impl(const Law& law, const double* contact_radius);
  template <class Law>
  double critical_time_step_impl(const Law& law) const;
  /// U_n of ball–ball contact c at the current positions (minimum image).
  double pair_overlap(std::size_t c, const double* contact_radius) const;
  /// Sets the velocity of every servo wall from its stress of this cycle (docs/model.md §4.4).
  void apply_servo();
  void gather_forces();
  /// The parts of the model that the crushing steps work on (src/crushing/ sees no Simulation).
  CrushingTarget crushing_target() {
    return {particles, contacts, bonds, walls, domain, step, time, stage_index};
  }
  void advance_boundaries();
};

}  // namespace dembreak
