#pragma once
// Grain crushing (docs/model.md §6): the characteristic-stress criterion σ_ch = F_max/D² ≥ σ_crush
// (§6.1), per-grain strengths from a seeded distribution (§6.2), the stiffness reduction of a
// crushed grain (§6.3) and its recovery as the local porosity falls (§6.4), and the crushing log.
//
// The state a grain carries lives in ParticleStore (crush_strength, crush_porosity,
// crush_factor, the `crushed` flag), so that it follows re-sorting and deletion with the ball.
// The model holds the crushing model and runs it inside its cycle, so crushing lies below the
// engine (ARCHITECTURE.md, "Layering"): its steps see the model's parts (CrushingTarget), not the
// Simulation.
#include <cstdint>
#include <span>
#include <vector>

#include "bond/BondStore.h"
#include "contact/ContactStore.h"
#include "core/Domain.h"
#include "core/ParticleStore.h"
#include "core/Vec3.h"
#include "region/ColumnPorosity.h"
#include "wall/Wall.h"

namespace dembreak {

enum class CrushStrengthDistribution : std::uint8_t { weibull, constant, normal };
/// Which normal force enters F_max (docs/model.md §6.1).
enum class CrushForce : std::uint8_t {
  total,        ///< F_n + F̄_n (linear + bond), compressive part only
  linear_only,  ///< the linear F_n, as a PFC 4 FISH loop over c_nforce sees it
};
/// Stiffness recovery law (docs/model.md §6.4).
enum class CrushRecovery : std::uint8_t {
  relative,  ///< φ0 = φ_c,p, φ_min = φ_c,p − Δφ_rec
  absolute,  ///< fixed φ0 and φ_min for every grain (e.g. 0.34 and 0.325)
  none,      ///< a crushed grain keeps its reduced stiffness
};

struct CrushingSettings {
  bool enabled = false;
  CrushStrengthDistribution distribution = CrushStrengthDistribution::weibull;
  double mean_strength = 60e6;      ///< mean σ_crush [Pa] (Nakata et al. 2001, quartz)
  double weibull_modulus = 3.0;     ///< m; σ_0 = mean/Γ(1 + 1/m)
  double strength_sd = 15e6;        ///< normal: standard deviation [Pa]
  double strength_min = 5e6;        ///< normal: truncation point [Pa]
  bool size_effect = false;         ///< Weibull: σ_0 ∝ (D/D_ref)^(−3/m)
  double reference_diameter = 1.7e-3;  ///< D_ref of the size effect [m] (mean D of U(0.4, 1.3) mm radii)
  CrushForce force = CrushForce::total;
  double crushed_stiffness_factor = 0.5;  ///< f_p set on crushing (§6.3)
  /// Contact radius of a crushed grain over its radius (1: the study's model). Below 1 the
  /// fragments repack into the pores: an inelastic compaction the stiffness reduction lacks.
  double crushed_radius_factor = 1.0;
  CrushRecovery recovery = CrushRecovery::relative;
  double recovery_porosity_drop = 0.015;     ///< Δφ_rec (relative law)
  double recovery_porosity_initial = 0.34;   ///< φ0 (absolute law)
  double recovery_porosity_min = 0.325;      ///< φ_min (absolute law)
  double local_porosity_radius = 3e-3;       ///< R_loc of the vertical column [m]
  double lattice_spacing = 1e-4;             ///< δ of the column partition (§7.3) [m]
  std::uint64_t check_interval = 500;        ///< cycles between local-porosity updates
  bool scales_bonds = false;  ///< crush_scales_bonds: a grain's bonds follow its factor f_p
  bool breaks_bonds = false;  ///< crush_breaks_bonds: crushing releases the grain's intact bonds
  std::uint64_t seed = 1;     ///< strengths are drawn from (seed, particle id)
};

/// One crushing event (the row of crushing.csv).
struct CrushEvent {
  std::uint64_t step = 0;
  double time = 0.0;
  std::uint32_t stage = 0;  ///< index into Simulation::stage_names
  std::uint64_t id = 0;
  Vec3 position{};
  double radius = 0.0;
  double sigma_ch = 0.0;  ///< F_max/D² at crushing [Pa]
  double strength = 0.0;  ///< σ_crush,p [Pa]
};

/// σ_crush of the particle with this id and radius: a draw from the settings' distribution with
/// a generator seeded by (seed, id), so that it depends on neither slot order nor the moment of
/// assignment (docs/model.md §6.2).
double crushing_strength(const CrushingSettings& s, std::uint64_t id, double radius);

/// f_p before the ratchet (docs/model.md §6.4):
/// f_c + (1 − f_c) clamp((φ0 − φ_loc)/(φ0 − φ_min), 0, 1), f_c the crushed factor (f_c for
/// recovery `none`).
double recovered_crush_factor(const CrushingSettings& s, double crush_porosity, double local_porosity);

/// The parts of the model the crushing steps read and write: the balls, the ball–ball contacts
/// and their bonds (crush_scales_bonds, crush_breaks_bonds), the walls (their contacts enter
/// F_max; the platens give the columns' height), the cell, and the clock the events record.
struct CrushingTarget {
  ParticleStore& particles;
  ContactStore& contacts;
  BondStore& bonds;
  std::span<const Wall> walls;
  const Domain& domain;
  std::uint64_t step;
  double time;
  std::uint32_t stage_index;  ///< index into Simulation::stage_names
};

class CrushingModel {
 public:
  CrushingSettings settings;
  std::vector<CrushEvent> events;
  /// Every particle with an id below this has its strength (a new id triggers assign_strengths).
  std::uint64_t strengths_assigned_below = 0;

  /// Draws σ_crush of the particles that have none yet.
  void assign_strengths(ParticleStore& particles);
  /// A contact force that reached the crushing force σ_crush D² of the grain in `slot`.
  struct Candidate {
    std::uint32_t slot;
    double force;
  };
  /// Before the ball–ball forces of a cycle: draws missing strengths, returns σ_crush D² per slot
  /// (+∞ for a grain that cannot crush) and empties the hit list of each of `blocks` force blocks.
  const double* begin_cycle(ParticleStore& particles, std::size_t blocks);
  /// The force loop's hits of one block (the compressive normal force of each contact that
  /// reached one of its grains' crushing force, docs/model.md §6.1), in contact order.
  std::vector<Candidate>& block_hits(std::size_t block) { return hits_[block]; }
  /// After the forces of the cycle: adds the ball–wall contacts (WallContact::fn), then crushes
  /// and logs every grain that reached its strength, F_max being its largest such force.
  void check(const CrushingTarget& model);
  /// Recovery of §6.4 for every crushed grain not yet back to f = 1, from its current local
  /// porosity. Returns whether any factor rose (the time step must then be re-checked).
  bool update_recovery(const CrushingTarget& model);

 private:
  std::vector<std::vector<Candidate>> hits_;  ///< per force block, then per wall
  std::vector<double> threshold_;            ///< σ_crush D² per slot, +∞ if it cannot crush
  std::size_t force_blocks_ = 0;             ///< force blocks of this cycle (the first lists of hits_)
  /// Sets f_p of slot p to `factor` (stiffness_factor and bonds follow, §6.3).
  void set_factors(const CrushingTarget& model, std::span<const std::uint32_t> slots, std::span<const double> factors);
};

}  // namespace dembreak
