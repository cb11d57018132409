#pragma once
// Breakout metrics of docs/model.md §9 from plain inputs (no Simulation, no scenario layer): the
// porosity fields of the pre-drilling state P and the final state F on square columns through
// the full height, the compacted cells, the band on each side of the hole (θ_b = ±90°, along σh),
// its length, width and porosity, the broken-bond density along it, the damage counts and the
// principal orientation of the damage. Angles are measured from +x (σH) counter-clockwise.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/Vec3.h"
#include "region/Region.h"

namespace dembreak::breakout {

/// One particle of a state: its id (matches P to F, §9 step 0), centre and radius.
struct ParticleRecord {
  std::uint64_t id = 0;
  Vec3 position{};
  double radius = 0.0;
};

enum class BreakMode : std::uint8_t { tension, shear };

/// A bond failure of the crack log: step, stage index (into `stage_names`), mode, contact point.
struct BondBreakEvent {
  std::uint64_t step = 0;
  std::uint32_t stage = 0;
  BreakMode mode = BreakMode::tension;
  Vec3 point{};
};

/// A grain crushing event (docs/model.md §6): step, stage index, the particle and its centroid.
struct CrushEvent {
  std::uint64_t step = 0;
  std::uint32_t stage = 0;
  std::uint64_t particle_id = 0;
  Vec3 position{};
};

enum class BandRule : std::uint8_t {
  porosity,             ///< compacted: φ_s^P − φ_s^F ≥ Δφ_th (§9 step 2)
  porosity_or_crushed,  ///< … or the cell holds the centroid of a grain crushed after P
};

/// The parameters of the §9 table, all configurable.
struct BreakoutParameters {
  double cell_size = 1e-3;                ///< h [m]
  double smoothing_radius = 2e-3;         ///< R_sm [m]
  double threshold = 0.005;               ///< Δφ_th
  double window_half_width_deg = 30.0;    ///< window θ_b ± this
  double station_spacing = 1e-3;          ///< width stations every this [m] …
  double station_first_offset = 2e-3;     ///< … from ρ = a + this …
  double station_last_offset = 2e-3;      ///< … to L_± − this
  double arc_sampling = 1e-4;             ///< spacing of the samples along each station's arc [m]
  double bin_width = 2.5e-3;              ///< Δs of the bond density [m]
  BandRule band_rule = BandRule::porosity;
  double wall_touch_distance = 3e-3;      ///< a band touches the wall with a cell at ρ ≤ a + this
  double lattice_spacing = 1e-4;          ///< δ of the column partition (§7.3)
  /// §9 step 1 excludes the cells whose centre lies in the hole. A cell straddling the wall
  /// then fills as the wall converges, which reads as compaction even in an elastic control
  /// run; true also excludes every cell reaching into ρ < a.
  bool exclude_cells_overlapping_hole = false;
};

/// The state of the specimen at P or F: particles and the platen separation H.
struct StateInput {
  std::vector<ParticleRecord> particles;
  double height = 0.0;  ///< column height H: the current platen separation (§7.3)
};

struct BreakoutInput {
  VerticalAxis axis{};
  double hole_radius = 0.0;  ///< a
  /// Lateral extent the cell grid covers: [x_lo, x_hi) × [y_lo, y_hi).
  double x_lo = 0.0, y_lo = 0.0, x_hi = 0.0, y_hi = 0.0;
  /// P: every particle of the pre-drilling state; those that do not survive into F are dropped
  /// here by id (§9 step 0).
  StateInput pre_drill;
  StateInput final_state;
  std::vector<BondBreakEvent> bond_breaks;
  std::vector<CrushEvent> crushing;  ///< the crushing log (docs/model.md §6.1)
  /// P's step count. An event is logged with the step count at the start of its cycle, so those
  /// of the first cycle after P carry this value: events with step >= this are "after P".
  std::uint64_t pre_drill_step = 0;
  std::vector<std::string> stage_names;
};

/// Square cells of size h anchored on the hole axis (the axis is a cell corner, so the two
/// sides are sampled alike): only whole cells inside the lateral extent. Cell (i, j) spans
/// [x0 + i h, x0 + (i+1) h) × [y0 + j h, y0 + (j+1) h).
struct CellGrid {
  double x0 = 0.0, y0 = 0.0, h = 1e-3;
  int nx = 0, ny = 0;
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i); }
  double centre_x(int i) const { return x0 + (i + 0.5) * h; }
  double centre_y(int j) const { return y0 + (j + 0.5) * h; }
  /// Cell holding (x, y), or nullopt outside the grid.
  std::optional<std::size_t> cell_of(double x, double y) const;
};
CellGrid make_grid(const VerticalAxis& axis, double x_lo, double y_lo, double x_hi, double y_hi, double h);

/// Solid volume of every cell: one pass over the particles, each adding its column partial
/// volume (docs/model.md §7.3, measure's `column_partial_volume`) to the cells its disc covers.
std::vector<double> cell_solid_volumes(const CellGrid& grid, const std::vector<ParticleRecord>& particles,
                                       double lattice_spacing);

/// φ_s(c) = 1 − Σ_{c'} V_s(c') / (N_{c'} h² H) over the non-excluded cells c' with centres within
/// R_sm of c's (§9 step 1); NaN for excluded cells.
std::vector<double> smoothed_porosity(const CellGrid& grid, const std::vector<double>& solid_volume,
                                      const std::vector<std::uint8_t>& excluded, double height, double smoothing_radius);

/// The per-cell fields the band geometry works on; set by hand in tests.
struct CellField {
  CellGrid grid;
  std::vector<std::uint8_t> excluded;  ///< centre inside the hole, ρ < a
  std::vector<double> porosity_pre, porosity_final;  ///< φ_s^P, φ_s^F
  std::vector<double> solid_pre, solid_final;        ///< V_s^P, V_s^F (unsmoothed)
  std::vector<std::uint8_t> crushed;                 ///< holds the centroid of a grain crushed after P
  double height_pre = 0.0, height_final = 0.0;
};

struct WidthStation {
  int side = 0;          ///< +1: θ_b = +90°, −1: θ_b = −90°
  double radius = 0.0;   ///< ρ_k
  double width = 0.0;    ///< w_k = ρ_k × angular extent of the run
};

/// One side of the hole (θ_b = ±90°).
struct BandSide {
  int side = 0;
  bool found = false;
  std::size_t components_touching_wall = 0;  ///< 8-connected components reaching ρ ≤ a + 3 mm
  std::vector<std::size_t> cells;            ///< band cells, increasing index
  double length = 0.0;                       ///< L_± = max ρ(centre) + h/2 (§9 step 4)
  double max_delta_porosity_at_wall = 0.0;   ///< largest Δφ of the window's cells at ρ ≤ a + 3 mm
};

struct BandGeometry {
  std::vector<std::uint8_t> compacted;  ///< §9 step 2, per cell
  std::vector<std::int8_t> band_side;   ///< +1, −1 for band cells, 0 otherwise
  BandSide plus, minus;
  bool found = false;                   ///< a band on at least one side
  std::string reason;                   ///< why not, when !found
  double length = 0.0;                  ///< L = ½(L_+ + L_−); the one side's L_± if only one is found
  std::vector<WidthStation> stations;   ///< stations that crossed the band
  std::size_t stations_without_band = 0;
  double width_mean = 0.0, width_sd = 0.0;  ///< over the stations of both sides (population sd)
  double porosity_final = 0.0, porosity_pre = 0.0;  ///< φ_band, φ_band^P (§9 step 6)
  double max_delta_porosity_in_window = 0.0;  ///< for the control-run calibration of Δφ_th (§9 step 2)
};

/// §9 steps 2–6 on a cell field.
BandGeometry find_band(const CellField& field, const VerticalAxis& axis, double hole_radius,
                       const BreakoutParameters& params);

/// Broken-bond density along the band (§9 step 7): bin k covers s = ρ − a in [kΔs, (k+1)Δs).
struct DensityBin {
  double s_lo = 0.0, s_hi = 0.0;
  std::size_t bonds = 0, bonds_plus = 0, bonds_minus = 0;
  double density = 0.0;  ///< bonds / Δs [1/m], over the full height
};
std::vector<DensityBin> bond_density(const BandGeometry& band, const CellField& field, const VerticalAxis& axis,
                                     double hole_radius, const std::vector<BondBreakEvent>& after_pre_drill,
                                     const BreakoutParameters& params);

struct DamageOrientation {
  bool defined = false;
  /// Mean axis of the damage directions θ_i about the hole axis, every event weighted alike:
  /// ½ atan2(Σ sin 2θ_i, Σ cos 2θ_i) in [0°, 180°) from +x (axial directional statistics).
  double angle_deg = 0.0;
  /// |Σ e^{2iθ_i}| / n: 1 when every event lies on one axis through the hole, 0 when the
  /// directions are spread evenly.
  double concentration = 0.0;
  /// Major axis of the second moment Σ Δx Δxᵀ about the hole axis, in [0°, 180°): each event
  /// weighted by ρ², so the damage farthest from the hole (at the servo walls) dominates it.
  double second_moment_angle_deg = 0.0;
  double eigenvalue_ratio = 0.0;  ///< λ_min / λ_max of that second moment: 1 isotropic, 0 a line
  std::size_t points = 0;
};
/// Orientation of the damage about the hole axis (§9 step 8): the mean axis of its directions,
/// and the principal axis of its positions.
DamageOrientation damage_orientation(const std::vector<Vec3>& points, const VerticalAxis& axis);

struct StageCounts {
  std::size_t tension = 0, shear = 0, crushed = 0;
};

struct BreakoutResult {
  CellField field;
  BandGeometry band;
  std::vector<DensityBin> density;
  DamageOrientation orientation;
  std::size_t surviving_particles = 0, deleted_particles = 0;
  // After P (§9 step 8).
  std::size_t tension_after = 0, shear_after = 0, crushed_after = 0;
  std::size_t crushed_in_band = 0;        ///< centroid in a band cell
  std::size_t bonds_in_band = 0;          ///< contact point in a band cell
  std::size_t bonds_in_band_dilated = 0;  ///< … or in a cell next to one (the density's set)
  StageCounts whole_run;
  std::vector<StageCounts> by_stage;      ///< indexed like stage_names (whole run)
};

/// §9 steps 0–8. Throws InputError when the hole radius does not fit the states (no particle
/// deleted, or particles deleted far outside it, or survivors well inside it).
BreakoutResult analyse_breakout(const BreakoutInput& input, const BreakoutParameters& params = {});

}  // namespace dembreak::breakout
