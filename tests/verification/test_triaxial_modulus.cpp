// The triaxial test's small-strain modulus: on an elastic bonded packing,
// E50 from the constant-rate triaxial loading agrees with the modulus of an independent,
// stress-controlled step: the platens servo from σ3 to σ3 + q50 with the lateral walls held at
// σ3, and E = Δq / Δε_a from the equilibrated wall positions (docs/model.md §4.3, §4.4).
#include <gtest/gtest.h>

#include <cmath>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "specimen/BondInstaller.h"
#include "specimen/DensePacking.h"
#include "triaxial/TriaxialTest.h"

namespace dembreak {
namespace {

/// Cycles in blocks of 100 until every servo wall is within `tol` of its final target with the
/// ramp done and R_unb < 0.01; false after max_cycles.
bool servo_to_rest(Simulation& sim, double tol, std::uint64_t max_cycles) {
  for (std::uint64_t c = 0; c < max_cycles; c += 100) {
    sim.cycle(100);
    bool met = true;
    for (std::size_t w = 0; w < sim.walls.size(); ++w) {
      const Wall& wall = sim.walls[w];
      if (wall.servo.active)
        met = met && wall.servo.ramp_finished() &&
              std::abs(sim.wall_stress(w) - wall.servo.ramp_end) <= tol * wall.servo.ramp_end;
    }
    if (met && sim.unbalanced_force_ratio() < 0.01) return true;
  }
  return false;
}

double gap(const Simulation& sim, std::size_t lo, std::size_t hi) {
  return dot(sim.walls[hi].point - sim.walls[lo].point, sim.walls[lo].normal);
}

TEST(verificationTriaxial, SmallStrainModulusAgreesWithAStressControlledStep) {
  constexpr double confining = 1e6;
  Simulation sim;
  build_dense_packing(sim, 600, 11);
  for (std::size_t w = 0; w < sim.walls.size(); ++w) sim.walls[w].servo.start_ramp(sim.wall_stress(w), confining, 3000);
  ASSERT_TRUE(servo_to_rest(sim, 0.01, 60000));
  // Every pair within 0.1 mm bonded with unbreakable cement and no sliding: an elastic specimen
  // whose modulus does not depend on the loading path.
  BondSettings bonds;
  bonds.gap_tolerance = 1e-4;
  bonds.cement_modulus = 20e9;
  bonds.tensile_strength = Distribution::constant(1e15);
  bonds.cohesion = Distribution::constant(1e15);
  Random rng(3);
  ASSERT_GT(install_bonds(sim, bonds, rng).installed, 1500u);  // about five bonds per ball: a rigid network
  sim.update_time_step();
  for (auto& mu : sim.particles.friction) mu = 1e3;
  ASSERT_TRUE(servo_to_rest(sim, 0.005, 60000));

  Simulation triaxial = sim;
  TriaxialSettings s;
  s.confining_stress = confining;
  s.axial_strain_rate = 0.5;
  s.max_axial_strain = 1e-3;
  s.post_peak_drop = 0.0;
  s.ramp_cycles = 0;
  const TriaxialResult r = run_triaxial_test(triaxial, s, [&](std::uint64_t n) { triaxial.cycle(n); });
  ASSERT_EQ(r.stop, TriaxialStop::max_axial_strain);
  ASSERT_TRUE(r.isotropic_converged);
  const double q50 = 0.5 * r.elastic.peak_deviatoric_stress;
  ASSERT_GT(q50, 1e6);  // well above the confinement: a real loading, not noise
  EXPECT_LT(r.inertial_number_max, 1e-4);

  // The independent measure, from the same starting state.
  Simulation step = sim;
  const TriaxialBox box = find_triaxial_box(step, 2);
  const double h0 = gap(step, box.platen_lo, box.platen_hi);
  auto q_now = [&] {
    double lateral = 0.0;
    for (const auto& pair : box.lateral) lateral += 0.25 * (step.wall_stress(pair[0]) + step.wall_stress(pair[1]));
    return 0.5 * (step.wall_stress(box.platen_lo) + step.wall_stress(box.platen_hi)) - lateral;
  };
  const double q_start = q_now();
  for (const std::size_t w : {box.platen_lo, box.platen_hi})
    step.walls[w].servo.start_ramp(step.wall_stress(w), confining + q50, 5000);
  ASSERT_TRUE(servo_to_rest(step, 0.002, 100000));
  const double strain = 1.0 - gap(step, box.platen_lo, box.platen_hi) / h0;
  const double modulus = (q_now() - q_start) / strain;
  EXPECT_NEAR(r.elastic.young_modulus_50, modulus, 0.10 * modulus)
      << "E50 " << r.elastic.young_modulus_50 << " Pa, stress-controlled step " << modulus << " Pa";
}

}  // namespace
}  // namespace dembreak
