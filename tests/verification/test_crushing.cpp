// Grain crushing (docs/model.md §6): a grain between two closing platens crushes when its largest
// contact force reaches σ_crush D² (§6.1) and its wall springs halve (§6.3, mirror wall of §1.2);
// a crushed–intact pair of equal balls keeps 2/3 of its normal stiffness, a crushed–crushed pair
// 1/2 (series rule); the stored shear force is kept; the recovery law follows the local column
// porosity and ratchets (§6.4); the crushing log is independent of the thread count.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "core/Random.h"
#include "crushing/CrushingModel.h"
#include "engine/Simulation.h"
#include "measure/Measurement.h"
#include "region/Region.h"
#include "specimen/DensePacking.h"
#include "bond_helpers.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
constexpr double mm = 1e-3;
constexpr double ec = 7e9;  // Table 1 contact modulus

LinearContact pfc4_law() {
  LinearContact law;
  law.convention = StiffnessConvention::pfc4;
  law.modulus = ec;
  law.kn_over_ks = 5.0;
  return law;
}

ParticleInit fixed_ball(const Vec3& x, double r) {
  ParticleInit p;
  p.position = x;
  p.radius = r;
  p.density = 2650.0;
  p.friction = 0.5;
  p.flags = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
  return p;
}

CrushingSettings constant_strength(double strength) {
  CrushingSettings s;
  s.enabled = true;
  s.distribution = CrushStrengthDistribution::constant;
  s.mean_strength = strength;
  s.recovery = CrushRecovery::none;
  return s;
}

// ------------------------------------------------------------ single grain, platens ---------

/// Two platens closing at speed v on a fixed grain of radius r: both carry the same force.
Simulation grain_between_platens(double r, double strength, double dt, double v) {
  Simulation sim;
  sim.contact_law.linear = pfc4_law();
  sim.integration.local_damping = 0.0;
  sim.integration.fixed_timestep = dt;
  sim.domain.lo = Vec3{-5 * mm, -5 * mm, -5 * mm};
  sim.domain.hi = Vec3{5 * mm, 5 * mm, 5 * mm};
  sim.walls.emplace_back("bottom", Vec3{0, 0, -r - 1e-6}, Vec3{0, 0, 1});
  sim.walls.emplace_back("top", Vec3{0, 0, r + 1e-6}, Vec3{0, 0, -1});
  for (auto& w : sim.walls) w.velocity = v;
  sim.particles.add(fixed_ball(Vec3{}, r));
  sim.crushing.settings = constant_strength(strength);
  return sim;
}

TEST(verificationCrushing, GrainBetweenPlatensCrushesAtStrengthTimesDiameterSquared) {
  const dembreak::verification::SingleThread one_thread;
  const double r = 0.85 * mm, strength = 60e6, dt = 1e-7, v = 0.05;
  Simulation sim = grain_between_platens(r, strength, dt, v);

  const double threshold = strength * (2 * r) * (2 * r);  // 173.4 N (docs/model.md §6.1)
  const double k_intact = 2.0 * ec * r;                   // mirror wall, K = 2 E_c R (§1.2)
  const double df_step = k_intact * v * dt;               // force increment of one step
  auto overlap = [&](std::size_t w) { return r - sim.walls[w].distance(sim.particles.position[0]); };
  auto contact = [&](std::size_t w) -> const WallContact& { return sim.walls[w].contacts.at(0); };

  double f_before = 0.0, k_before = 0.0;
  for (int k = 0; k < 20000 && sim.crushing.events.empty(); ++k) {
    f_before = sim.walls.empty() || sim.walls[0].contacts.empty() ? 0.0 : contact(0).fn;
    const double u = overlap(0);  // the overlap this cycle's forces see (walls move after them)
    sim.cycle_once();
    if (contact(0).fn > 0.0) k_before = contact(0).fn / u;
  }
  ASSERT_EQ(sim.crushing.events.size(), 1u) << "the grain did not crush";
  const CrushEvent& e = sim.crushing.events[0];
  const double f_crush = e.sigma_ch * (2 * r) * (2 * r);
  std::printf("  crushed at step %llu: F = %.4f N, σ_crush D² = %.4f N, one step adds %.4f N\n",
              static_cast<unsigned long long>(e.step), f_crush, threshold, df_step);
  EXPECT_LT(f_before, threshold) << "the grain should have crushed a step earlier";
  EXPECT_GE(f_crush, threshold);
  EXPECT_LE(f_crush - threshold, df_step * (1 + 1e-9));
  EXPECT_NEAR(f_crush, contact(0).fn, 1e-12 * f_crush) << "F_max is the wall contact force";
  EXPECT_EQ(e.strength, strength);
  EXPECT_EQ(e.radius, r);
  EXPECT_NEAR(k_before, k_intact, 1e-9 * k_intact);

  // §6.3: f_p = 0.5, and the ball's wall contacts halve (the mirror wall uses its current spring).
  EXPECT_EQ(sim.particles.stiffness_factor[0], 0.5);
  EXPECT_EQ(sim.particles.crush_factor[0], 0.5);
  EXPECT_TRUE(has_flag(sim.particles.flags[0], ParticleFlag::crushed));
  for (std::size_t w = 0; w < 2; ++w) {
    const double u = overlap(w);
    sim.cycle_once();
    const double k_after = contact(w).fn / u;
    EXPECT_NEAR(k_after / k_before, 0.5, 1e-9) << "wall " << sim.walls[w].name;
  }
  // Each grain crushes at most once (§6.1), however far the platens close.
  sim.cycle(10000);
  EXPECT_GT(contact(0).fn, 2.0 * threshold);
  EXPECT_EQ(sim.crushing.events.size(), 1u);
}

// A crushed grain whose fragments repack (crushed_radius_factor s < 1): the wall springs see the
// contact radius s R from the next cycle on, so with the platens at rest the overlap is
// s R − d and the force K' (s R − d) (or nothing once s R < d); mass and solid radius stay.
TEST(verificationCrushing, CrushedRadiusFactorShrinksTheContactRadiusNotTheGrain) {
  const dembreak::verification::SingleThread one_thread;
  const double r = 0.85 * mm, strength = 60e6, dt = 1e-7, v = 0.05;
  for (const double s : {0.999, 0.9}) {
    Simulation sim = grain_between_platens(r, strength, dt, v);
    sim.crushing.settings.crushed_radius_factor = s;
    const double mass = sim.particles.mass[0];
    for (int k = 0; k < 20000 && sim.crushing.events.empty(); ++k) sim.cycle_once();
    ASSERT_EQ(sim.crushing.events.size(), 1u) << "the grain did not crush";
    for (auto& w : sim.walls) w.velocity = 0.0;
    EXPECT_EQ(sim.particles.contact_radius_factor[0], s);
    EXPECT_EQ(sim.particles.radius[0], r) << "the solid radius stays";
    EXPECT_EQ(sim.particles.mass[0], mass);
    sim.cycle_once();
    const double d = sim.walls[0].distance(sim.particles.position[0]);
    const double k_crushed = 2.0 * ec * (s * r) * 0.5;  // mirror wall 2 E_c R' at f_p = 0.5 (§1.2, §6.3)
    const double expected = std::max(0.0, k_crushed * (s * r - d));
    const double fn = sim.walls[0].contacts.empty() ? 0.0 : sim.walls[0].contacts.at(0).fn;
    std::printf("  s = %.3f: d = %.6f mm, F = %.4f N (expected %.4f N)\n", s, d / mm, fn, expected);
    EXPECT_NEAR(fn, expected, 1e-9 * std::max(1.0, expected));
    if (s == 0.9) EXPECT_EQ(fn, 0.0) << "a 10 % smaller contact radius opens the contact";
    else EXPECT_GT(fn, 0.0);
  }
}

// ------------------------------------------------------------ two balls, series rule --------

/// Normal force of an overlapping fixed pair of equal balls before and after crushing.
struct PairForces {
  double before = 0.0, after = 0.0;
  std::size_t crushed = 0;
};

PairForces press_pair(bool both_crush) {
  const dembreak::verification::SingleThread one_thread;
  const double r = 0.85 * mm, overlap = 20e-6;
  Simulation sim;
  sim.contact_law.linear = pfc4_law();
  sim.integration.local_damping = 0.0;
  sim.domain.lo = Vec3{-5 * mm, -5 * mm, -5 * mm};
  sim.domain.hi = Vec3{5 * mm, 5 * mm, 5 * mm};
  sim.particles.add(fixed_ball(Vec3{-(r - 0.5 * overlap), 0, 0}, r));
  sim.particles.add(fixed_ball(Vec3{r - 0.5 * overlap, 0, 0}, r));
  sim.crushing.settings = constant_strength(60e6);  // K U / D² = 82 MPa: above it
  sim.crushing.assign_strengths(sim.particles);
  if (!both_crush) sim.particles.crush_strength[1] = std::numeric_limits<double>::infinity();
  PairForces out;
  sim.cycle_once();
  out.before = sim.contacts.force_on_b.at(0).x;  // n = +x, F·n = F_n
  out.crushed = sim.crushing.events.size();
  sim.cycle_once();
  out.after = sim.contacts.force_on_b.at(0).x;
  EXPECT_NEAR(out.before, 2.0 * ec * r * overlap, 1e-9 * out.before) << "intact K_n = 2 E_c R (§1.2)";
  return out;
}

TEST(verificationCrushing, CrushedIntactPairKeepsTwoThirdsOfItsStiffness) {
  const PairForces f = press_pair(false);
  ASSERT_EQ(f.crushed, 1u);
  // k_A = 0.5 k, k_B = k in series: 0.5k·k/(1.5k) = (2/3)(k/2)   (docs/model.md §6.3)
  EXPECT_NEAR(f.after / f.before, 2.0 / 3.0, 1e-12);
}

TEST(verificationCrushing, CrushedCrushedPairKeepsHalfItsStiffness) {
  const PairForces f = press_pair(true);
  ASSERT_EQ(f.crushed, 2u);
  EXPECT_NEAR(f.after / f.before, 0.5, 1e-12);
}

TEST(verificationCrushing, StoredShearForceIsKeptAndLaterIncrementsUseTheSofterSpring) {
  // B slides tangentially past a fixed A (fixed velocity, sticking: μ = 10): F_s grows by
  // K_s v Δt per step. A crushes at step 20 on that step's forces; the stored F_s is kept
  // (docs/model.md §6.3; the drill would scale it by the stiffness ratio) and the next increment
  // uses (2/3) K_s.
  const dembreak::verification::SingleThread one_thread;
  const double r = 0.85 * mm, overlap = 20e-6, v = 1e-3, dt = 1e-8;
  Simulation sim;
  sim.contact_law.linear = pfc4_law();
  sim.integration.local_damping = 0.0;
  sim.integration.fixed_timestep = dt;
  sim.domain.lo = Vec3{-5 * mm, -5 * mm, -5 * mm};
  sim.domain.hi = Vec3{5 * mm, 5 * mm, 5 * mm};
  ParticleInit a = fixed_ball(Vec3{-(r - 0.5 * overlap), 0, 0}, r), b = fixed_ball(Vec3{r - 0.5 * overlap, 0, 0}, r);
  a.friction = b.friction = 10.0;
  b.velocity = Vec3{0, v, 0};
  sim.particles.add(a);
  sim.particles.add(b);
  sim.crushing.settings = constant_strength(60e6);
  sim.crushing.assign_strengths(sim.particles);
  auto& strength = sim.particles.crush_strength;
  strength[0] = strength[1] = std::numeric_limits<double>::infinity();
  sim.cycle(19);
  const double ks_intact = 2.0 * ec * r / 5.0, step_increment = ks_intact * v * dt;
  EXPECT_NEAR(norm(sim.contacts.shear_force.at(0)), 19 * step_increment, 1e-6 * step_increment);
  strength[sim.slot_of_id()[0]] = 60e6;  // K_n U / D² = 82 MPa: A crushes on the next step
  sim.cycle_once();
  ASSERT_EQ(sim.crushing.events.size(), 1u);
  EXPECT_EQ(sim.particles.stiffness_factor[sim.slot_of_id()[0]], 0.5);
  EXPECT_NEAR(norm(sim.contacts.shear_force[0]), 20 * step_increment, 1e-6 * step_increment);
  sim.cycle_once();
  EXPECT_NEAR(norm(sim.contacts.shear_force[0]), (20 + 2.0 / 3.0) * step_increment, 1e-6 * step_increment);
}

// ------------------------------------------------------------ bonded pair options ---------

struct BondedCrush {
  std::uint64_t step = 0;
  double f_max = 0.0;       ///< σ_ch D² logged
  double f_total = 0.0;     ///< F·n of the contact at the crushing step (linear + bond)
  double f_bond = 0.0;      ///< F̄_n at the crushing step
  BondState bond_state = BondState::intact;
  double bond_scale = 0.0;  ///< stiffness_scale after crushing
  std::size_t cracks = 0;
};

/// B pushed onto a fixed A at 0.1 m/s through an unbreakable bond; B cannot crush.
BondedCrush crush_bonded_pair(CrushForce force, bool breaks, bool scales) {
  const dembreak::verification::SingleThread one_thread;
  Simulation sim;
  verification::PairSpec ps;
  ps.fix_b = true;
  verification::build_bonded_pair(sim, ps, verification::constant_bond(20e9, 5.0, 1.0, 1e12, 1e12));
  EXPECT_EQ(sim.bonds.size(), 1u);
  sim.particles.velocity[1] = -0.1 * verification::unit(ps.normal);
  CrushingSettings s = constant_strength(20e6);  // σ D² = 80 N for D = 2 mm
  s.force = force;
  s.breaks_bonds = breaks;
  s.scales_bonds = scales;
  sim.crushing.settings = s;
  sim.crushing.assign_strengths(sim.particles);
  sim.particles.crush_strength[sim.slot_of_id()[1]] = std::numeric_limits<double>::infinity();
  BondedCrush out;
  for (int k = 0; k < 20000 && sim.crushing.events.empty(); ++k) sim.cycle_once();
  EXPECT_EQ(sim.crushing.events.size(), 1u);
  if (sim.crushing.events.empty()) return out;
  const CrushEvent& e = sim.crushing.events[0];
  EXPECT_EQ(e.id, 0u);
  out.step = e.step;
  out.f_max = e.sigma_ch * 4.0 * ps.radius * ps.radius;
  out.f_total = dot(sim.contacts.force_on_b.at(0), verification::unit(ps.normal));
  out.f_bond = sim.bonds.bond(0).fn;
  out.bond_state = sim.bonds.bond(0).state;
  out.bond_scale = sim.bonds.bond(0).stiffness_scale;
  out.cracks = sim.bonds.breaks.size();
  return out;
}

TEST(verificationCrushing, CrushForceTotalCountsTheBondAndLinearOnlyDoesNot) {
  const double threshold = 20e6 * 4e-6;
  const BondedCrush total = crush_bonded_pair(CrushForce::total, false, false);
  const BondedCrush linear = crush_bonded_pair(CrushForce::linear_only, false, false);
  std::printf("  total: step %llu (F̄_n = %.2f N); linear_only: step %llu (F̄_n = %.2f N)\n",
              static_cast<unsigned long long>(total.step), total.f_bond, static_cast<unsigned long long>(linear.step),
              linear.f_bond);
  // total: F_max = F_n + F̄_n at the crushing step.
  EXPECT_NEAR(total.f_max, total.f_total, 1e-9 * total.f_max);
  EXPECT_GE(total.f_max, threshold);
  EXPECT_GT(total.f_bond, 0.5 * threshold);
  // linear_only: F_max = F_n alone, reached later, while the bond carries more on top.
  EXPECT_GT(linear.step, total.step);
  EXPECT_GE(linear.f_max, threshold);
  EXPECT_NEAR(linear.f_max, linear.f_total - linear.f_bond, 1e-6 * linear.f_max);
  EXPECT_LT(linear.f_max - threshold, 1e-2 * threshold);
  // Bonds are unchanged by default (§6.3), and no crack is logged.
  EXPECT_EQ(total.bond_state, BondState::intact);
  EXPECT_EQ(total.bond_scale, 1.0);
  EXPECT_EQ(total.cracks, 0u);
}

TEST(verificationCrushing, BondOptionsScaleOrReleaseTheGrainsBonds) {
  const BondedCrush scaled = crush_bonded_pair(CrushForce::total, false, true);
  EXPECT_EQ(scaled.bond_state, BondState::intact);
  EXPECT_EQ(scaled.bond_scale, 0.5);
  const BondedCrush released = crush_bonded_pair(CrushForce::total, true, false);
  EXPECT_EQ(released.bond_state, BondState::removed);
  EXPECT_EQ(released.cracks, 0u) << "a bond released by crushing is not a crack";
}

// ------------------------------------------------------------ recovery (§6.4) ---------------

TEST(verificationCrushing, RecoveryFollowsLocalColumnPorosityAndRatchets) {
  const dembreak::verification::SingleThread one_thread;
  // One layer of fixed balls (R = 0.5 mm on a 1.2 mm square lattice) between platens 2 mm apart.
  Simulation sim;
  sim.contact_law.linear = pfc4_law();
  sim.domain.lo = Vec3{0, 0, 0};
  sim.domain.hi = Vec3{12 * mm, 12 * mm, 2 * mm};
  sim.walls.emplace_back("zmin", Vec3{0, 0, 0}, Vec3{0, 0, 1});
  sim.walls.emplace_back("zmax", Vec3{0, 0, 2 * mm}, Vec3{0, 0, -1});
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      sim.particles.add(fixed_ball(Vec3{(0.6 + 1.2 * i) * mm, (0.6 + 1.2 * j) * mm, 1 * mm}, 0.5 * mm));
  CrushingSettings s = constant_strength(1e15);  // nothing crushes by force here
  s.recovery = CrushRecovery::relative;
  s.recovery_porosity_drop = 0.015;
  s.check_interval = 10;
  sim.crushing.settings = s;
  sim.refresh_neighbors();  // the first build re-sorts the balls: slots are final after it
  const std::uint64_t target_id = 44;  // the ball at (5.4, 5.4) mm, its column well inside the layer
  auto slot_of_target = [&] { return sim.slot_of_id()[target_id]; };
  const std::uint32_t target = slot_of_target();
  const Vec3 centre = sim.particles.position[target];
  ASSERT_NEAR(centre.x, 5.4 * mm, 1e-12);
  ASSERT_NEAR(centre.y, 5.4 * mm, 1e-12);
  const DiscColumn column{centre.x, centre.y, s.local_porosity_radius};
  auto porosity = [&] { return measure_region(sim, column).porosity; };

  // The grid pass of the model equals the measurement of §7.3 (up to summation order).
  const std::vector<std::uint32_t> slots{target};
  const double phi0 = porosity();
  EXPECT_NEAR(local_column_porosity(sim, slots, s.local_porosity_radius, s.lattice_spacing)[0], phi0, 1e-12);
  EXPECT_GT(phi0, 0.5);
  EXPECT_LT(phi0, 0.95);

  // Crushed at φ_c = φ0 + Δφ/2: the next update sets f = 0.5 + 0.5·0.5 = 0.75.
  auto& p = sim.particles;
  p.flags[target] |= static_cast<std::uint8_t>(ParticleFlag::crushed);
  p.crush_factor[target] = p.stiffness_factor[target] = 0.5;
  p.crush_porosity[target] = phi0 + 0.5 * s.recovery_porosity_drop;
  sim.cycle(10);
  EXPECT_NEAR(p.crush_factor[target], 0.75, 1e-9);
  EXPECT_EQ(p.stiffness_factor[target], p.crush_factor[target]);

  // Grains added inside the column lower φ_loc: f rises along the law.
  const double phi_c = p.crush_porosity[target];
  for (const Vec3 offset : {Vec3{1.2 * mm, 0.6 * mm, 0}, Vec3{-0.6 * mm, -1.2 * mm, 0}})
    p.add(fixed_ball(centre + offset, 0.3 * mm));
  const double phi1 = porosity();
  const double expected1 = 0.5 + 0.5 * std::clamp((phi_c - phi1) / s.recovery_porosity_drop, 0.0, 1.0);
  ASSERT_GT(expected1, 0.76);
  ASSERT_LT(expected1, 0.99);
  sim.cycle(10);
  EXPECT_NEAR(p.crush_factor[slot_of_target()], expected1, 1e-9);

  // Removing them raises φ_loc again: the law alone would give 0.75, the ratchet keeps f.
  std::vector<std::uint8_t> remove(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) remove[i] = p.radius[i] < 0.4 * mm ? 1 : 0;
  sim.remove_particles(remove);
  EXPECT_NEAR(porosity(), phi0, 1e-12);
  sim.cycle(10);
  EXPECT_NEAR(p.crush_factor[slot_of_target()], expected1, 1e-9);

  // Enough solid to pass φ_c − Δφ: f is back to 1 and stays there.
  for (const Vec3 offset : {Vec3{1.2 * mm, 0.6 * mm, 0}, Vec3{-0.6 * mm, -1.2 * mm, 0}, Vec3{0.6 * mm, 1.2 * mm, 0},
                            Vec3{-1.2 * mm, 0.6 * mm, 0}, Vec3{0.6 * mm, -0.6 * mm, 0}})
    p.add(fixed_ball(centre + offset, 0.3 * mm));
  ASSERT_LT(porosity(), phi_c - s.recovery_porosity_drop);
  sim.cycle(10);
  EXPECT_EQ(p.crush_factor[slot_of_target()], 1.0);
  EXPECT_EQ(p.stiffness_factor[slot_of_target()], 1.0);
  EXPECT_TRUE(sim.crushing.events.empty());
}

// ------------------------------------------------------------ determinism -------------------

/// The dense packing (at ~130 MPa) compressed by its top wall: many grains crush.
Simulation crushing_packing() {
  Simulation sim;
  {
    const dembreak::verification::SingleThread one_thread;
    build_dense_packing(sim, 3000, 7);
  }
  CrushingSettings s;
  s.enabled = true;
  s.mean_strength = 250e6;
  s.check_interval = 100;
  s.seed = 11;
  sim.crushing.settings = s;
  sim.walls[sim.wall_index("zmax")].velocity = 1.0;
  sim.neighbor.sort_interval = 100;  // re-sorts after grains have crushed: their state must follow
  return sim;
}

TEST(verificationCrushing, CrushingLogIsIndependentOfTheThreadCount) {
  Simulation one = crushing_packing();
  Simulation two = one;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  one.cycle(600);
  omp_set_num_threads(2);
  two.cycle(600);
  omp_set_num_threads(saved);
  const auto& a = one.crushing.events;
  const auto& b = two.crushing.events;
  std::size_t recovered = 0;
  for (double f : one.particles.crush_factor) recovered += f > 0.5 && f < 1.0 ? 1 : 0;
  std::printf("  %zu of %zu grains crushed, %zu partly recovered\n", a.size(), one.particles.size(), recovered);
  ASSERT_GT(a.size(), 20u) << "too few crushing events to test anything";
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].step, b[k].step) << k;
    EXPECT_EQ(a[k].id, b[k].id) << k;
    EXPECT_TRUE(a[k].position == b[k].position) << k;
    EXPECT_EQ(a[k].sigma_ch, b[k].sigma_ch) << k;
    EXPECT_EQ(a[k].strength, b[k].strength) << k;
  }
  EXPECT_EQ(one.particles.crush_factor, two.particles.crush_factor);
  EXPECT_EQ(one.particles.stiffness_factor, two.particles.stiffness_factor);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < one.particles.size(); ++i)
    differing += !(one.particles.position[i] == two.particles.position[i]);
  EXPECT_EQ(differing, 0u);
  // Every logged grain is crushed, once, and had reached its strength.
  std::vector<std::uint64_t> ids;
  for (const auto& e : a) {
    ids.push_back(e.id);
    EXPECT_GE(e.sigma_ch, e.strength);
  }
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "a grain crushed twice";
  std::size_t flagged = 0;
  for (auto f : one.particles.flags) flagged += has_flag(f, ParticleFlag::crushed) ? 1 : 0;
  EXPECT_EQ(flagged, a.size());
  // The per-grain state moved with its ball through the re-sorts.
  EXPECT_GT(one.counters.sorts, 2u);
  const auto slot = one.slot_of_id();
  const auto& p = one.particles;
  for (const auto& e : a) {
    const std::uint32_t q = slot[e.id];
    EXPECT_TRUE(has_flag(p.flags[q], ParticleFlag::crushed)) << e.id;
    EXPECT_EQ(p.crush_strength[q], e.strength) << e.id;
    EXPECT_EQ(p.radius[q], e.radius) << e.id;
    EXPECT_FALSE(std::isnan(p.crush_porosity[q])) << e.id;
    EXPECT_GE(p.crush_factor[q], 0.5) << e.id;
  }
  for (std::size_t q = 0; q < p.size(); ++q) {
    EXPECT_EQ(p.crush_strength[q], crushing_strength(one.crushing.settings, p.id[q], p.radius[q])) << q;
    EXPECT_EQ(p.stiffness_factor[q], p.crush_factor[q]) << q;
    if (!has_flag(p.flags[q], ParticleFlag::crushed)) {
      EXPECT_EQ(p.crush_factor[q], 1.0) << q;
    }
  }
}


// ------------------------------------------------------------ local porosity, many columns ---
// The recovery update sums many crushed grains' columns from one lattice deposit (non-periodic
// x-y) or walks each column's neighbours (few columns, or periodic): both must equal
// measure_region on the same disc, for columns inside, at the edge of and beyond the packing,
// and with balls smaller than the lattice spacing (the centre-point rule of §7.3).
/// `balls` fixed balls in a lx × ly × 3 mm box between two platens: radii 0.03–0.6 mm (a few
/// below δ = 0.1 mm), centres anywhere, overlaps allowed (the partition counts each ball's
/// volume on its own).
void scatter_balls(Simulation& sim, int balls, double lx, double ly, bool periodic, std::uint64_t seed) {
  sim.contact_law.linear = pfc4_law();
  sim.domain.lo = Vec3{0, 0, 0};
  sim.domain.hi = Vec3{lx, ly, 3 * mm};
  sim.domain.periodic[0] = sim.domain.periodic[1] = periodic;
  sim.walls.emplace_back("zmin", Vec3{0, 0, 0}, Vec3{0, 0, 1});
  sim.walls.emplace_back("zmax", Vec3{0, 0, 3 * mm}, Vec3{0, 0, -1});
  Random rng(seed);
  for (int k = 0; k < balls; ++k) {
    const double r = k % 25 == 0 ? 0.03 * mm : (0.1 + 0.5 * rng.uniform()) * mm;
    const Vec3 x{lx * rng.uniform(), ly * rng.uniform(), r + (3 * mm - 2 * r) * rng.uniform()};
    sim.particles.add(fixed_ball(x, r));
  }
  sim.refresh_neighbors();
}

void expect_columns_match_measurement(bool periodic, ColumnSum method) {
  const dembreak::verification::SingleThread one_thread;
  Simulation sim;
  scatter_balls(sim, 300, 10 * mm, 8 * mm, periodic, 7);
  std::vector<std::uint32_t> slots;
  for (std::uint32_t i = 0; i < sim.particles.size(); i += 7) slots.push_back(i);
  const double radius = 1.5 * mm, spacing = 1e-4;
  const std::vector<double> phi = local_column_porosity(sim, slots, radius, spacing, method);
  ASSERT_EQ(phi.size(), slots.size());
  for (std::size_t t = 0; t < slots.size(); ++t) {
    const Vec3 c = sim.particles.position[slots[t]];
    MeasureSettings settings;
    settings.lattice_spacing = spacing;
    const double expected = measure_region(sim, DiscColumn{c.x, c.y, radius}, settings).porosity;
    EXPECT_NEAR(phi[t], expected, 1e-12) << "column at (" << c.x << ", " << c.y << ")";
  }
}

TEST(verificationCrushing, LocalColumnPorosityFromTheLatticeDepositEqualsMeasurement) {
  expect_columns_match_measurement(false, ColumnSum::lattice);
}
// The deposit is split into bands of lattice rows, one per thread, above 4,096 balls: every
// lattice point must receive the same terms in the same order on any number of threads.
TEST(verificationCrushing, LatticeDepositIsBitIdenticalOnAnyThreadCount) {
  Simulation sim;
  scatter_balls(sim, 6000, 40 * mm, 30 * mm, false, 11);
  std::vector<std::uint32_t> slots;
  for (std::uint32_t i = 0; i < sim.particles.size(); i += 3) slots.push_back(i);
  const int threads_before = omp_get_max_threads();
  std::vector<std::vector<double>> runs;
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    runs.push_back(local_column_porosity(sim, slots, 1.5 * mm, 1e-4, ColumnSum::lattice));
  }
  omp_set_num_threads(threads_before);
  ASSERT_EQ(runs[0].size(), slots.size());
  for (std::size_t t = 0; t < slots.size(); ++t) {
    ASSERT_GT(runs[0][t], 0.0);
    ASSERT_EQ(runs[1][t], runs[0][t]) << "column " << t << ", 2 threads";
    ASSERT_EQ(runs[2][t], runs[0][t]) << "column " << t << ", 3 threads";
  }
}
TEST(verificationCrushing, LocalColumnPorosityColumnByColumnEqualsMeasurement) {
  expect_columns_match_measurement(false, ColumnSum::per_column);
}
TEST(verificationCrushing, LocalColumnPorosityInAPeriodicDomainEqualsMeasurement) {
  expect_columns_match_measurement(true, ColumnSum::automatic);
}

}  // namespace
