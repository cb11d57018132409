#pragma once
// A drained triaxial compression test on a specimen in a box of six planar walls, on the
// engine's lower-level API (no scenario layer): the lateral walls servo at the confining stress
// σ3 (docs/model.md §4.4), the two platens close at a constant axial strain rate, and the curve of
// stresses and strains is sampled from the walls (§4.3). Compression positive.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/Simulation.h"
#include "triaxial/TriaxialAnalysis.h"

namespace dembreak {

/// The six planar walls of a triaxial box: two platens normal to the axial axis and two facing
/// pairs of lateral walls.
struct TriaxialBox {
  int axis = 2;                              ///< axial direction (0 = x, 1 = y, 2 = z)
  std::size_t platen_lo = 0, platen_hi = 0;  ///< the platen with normal +e_axis, and the one with −e_axis
  std::size_t lateral[2][2]{};               ///< [lateral axis][lo, hi]
  int lateral_axis[2]{};
};

/// Finds the box about `axis`: one plane with normal +e_k and one with −e_k on every axis k.
/// Throws InputError naming the missing wall otherwise.
TriaxialBox find_triaxial_box(const Simulation& sim, int axis);

/// The uniform strain that best fits the balls' displacements since a reference state: the
/// displacement gradient L minimising Σ |u_i − ū − L (X_i − X̄)|², L = B A⁻¹ with
/// A = Σ X'X'ᵀ and B = Σ u'X'ᵀ (primes: deviations from the means), over the balls present in
/// both states (matched by id). Unlike the wall positions it does not follow a single
/// protruding surface grain, which an unconfined specimen's zero-stress lateral walls do.
class BulkStrainGauge {
 public:
  explicit BulkStrainGauge(const ParticleStore& reference);
  /// Compression-positive normal strains −L_kk.
  Vec3 normal_strain(const ParticleStore& current) const;

 private:
  std::vector<Vec3> reference_;
  std::vector<std::uint8_t> present_;
  Vec3 mean_{};
  double inverse_[3][3]{};
};

enum class TriaxialStop { max_axial_strain, post_peak_drop, max_cycles };
std::string to_string(TriaxialStop stop);

struct TriaxialSettings {
  int axis = 2;
  double confining_stress = 0.0;   ///< σ3 [Pa], ≥ 0
  double axial_strain_rate = 0.1;  ///< ε̇_a [1/s]: each platen moves at ε̇_a H0 / 2
  double max_axial_strain = 0.02;
  /// Stop once q has fallen this fraction below its peak (0 = only max_axial_strain stops).
  double post_peak_drop = 0.2;
  std::uint64_t sample_interval = 100;  ///< cycles between curve points
  // Isotropic phase: all six walls servo from their stress to σ3 (docs/model.md §4.4).
  std::uint64_t ramp_cycles = 20000;
  double tolerance = 0.005;   ///< |σ_w − σ3| ≤ tolerance × max(σ3, p_start)
  double until_ratio = 0.01;  ///< and R_unb below it (docs/model.md §5.5)
  std::uint64_t isotropic_max_cycles = 200000;
  std::uint64_t loading_max_cycles = 50'000'000;
  double relaxation = 0.5;  ///< servo gain α (§4.4)
  /// Servo speed cap as a multiple of the platen speed ε̇_a H0 / 2, in both phases. §4.4's cap of
  /// 1e-3 R_min per step is ~100 times the platen speed: a wall that loses contact (σ3 = 0) comes
  /// back at it and kicks the surface grains, which keeps R_unb near 1 and loosens the surface.
  double servo_speed_factor = 10.0;
};

/// One point of the curve. Strains from the wall positions relative to the start of axial
/// loading, compression positive: ε_a = 1 − H/H0, ε_lat,k = 1 − L_k/L_k0, ε_v = 1 − V/V0.
struct TriaxialSample {
  std::uint64_t cycles = 0;  ///< since the start of axial loading
  double axial_strain = 0.0;
  double lateral_strain[2]{};
  double volumetric_strain = 0.0;
  /// Best-fit uniform strain of the balls' displacements (compression positive), axial and lateral.
  double bulk_axial_strain = 0.0, bulk_lateral_strain[2]{};
  double axial_stress = 0.0;       ///< σ1: mean of the two platens [Pa]
  double lateral_stress = 0.0;     ///< σ3 measured: mean of the four lateral walls [Pa]
  double deviatoric_stress = 0.0;  ///< q = σ1 − σ3 measured
  /// I = ε̇_a d̄ sqrt(ρ/p), p = (σ1 + 2σ3)/3 (docs/model.md §3.5); 0 when p ≤ 0.
  double inertial_number = 0.0;
  std::size_t cracks_tension = 0, cracks_shear = 0;  ///< bond failures since the start of axial loading
};

struct TriaxialResult {
  double confining_stress = 0.0;
  // Isotropic phase.
  bool isotropic_converged = false;
  std::uint64_t isotropic_cycles = 0;
  double isotropic_unbalanced_ratio = 0.0;  ///< R_unb at the end of the phase
  double isotropic_largest_miss = 0.0;      ///< largest |σ_w − σ3| then [Pa]
  std::size_t isotropic_cracks_tension = 0, isotropic_cracks_shear = 0;
  // Axial loading.
  std::vector<TriaxialSample> curve;
  TriaxialStop stop = TriaxialStop::max_axial_strain;
  std::size_t peak = 0;              ///< index of the largest q in `curve`
  bool peak_passed = false;          ///< q fell by post_peak_drop after the peak (else the peak is the last high point)
  ElasticFromCurve elastic;          ///< E50, ν and the peak (elastic_from_curve), strains from the walls
  double bulk_poisson_ratio = 0.0;   ///< ν at the same point from the balls' best-fit strain
  /// The secants at q = 10 % of the peak (secant_at): the small-increment modulus and ν.
  SecantProperties initial, bulk_initial;
  double inertial_number_max = 0.0;  ///< over the samples with q ≥ 10 % of the peak
  double platen_velocity = 0.0;      ///< each platen [m/s]
};

/// Runs `cycle(n)` to advance the model n cycles (the caller may record, report progress or stop).
using CycleFunction = std::function<void(std::uint64_t)>;

/// Runs the isotropic phase and the axial loading on `sim` (which it changes). Throws
/// SimulationError when the loading exceeds loading_max_cycles.
TriaxialResult run_triaxial_test(Simulation& sim, const TriaxialSettings& s, const CycleFunction& cycle);

}  // namespace dembreak
