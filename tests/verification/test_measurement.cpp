// Measurement regions (docs/model.md §7): partial volumes and porosity against closed forms, the
// Love–Weber average stress of a compressed regular lattice against its wall stresses, and the
// cylindrical components against the closed-form rotation of a uniaxial stress.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "analytic/Kirsch.h"
#include "core/Random.h"
#include "engine/Simulation.h"
#include "measure/Measurement.h"
#include "region/Region.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
constexpr double pi = std::numbers::pi;
constexpr double mm = 1e-3;

double ball_volume(double r) { return 4.0 / 3.0 * pi * r * r * r; }

// ------------------------------------------------------------------ rotation (§7.2) ---------

TEST(verificationMeasurement, UniaxialStressRotatesIntoCylindricalClosedForm) {
  // σ = σ0 e_x⊗e_x: σ_rr = σ0 cos²θ, σ_θθ = σ0 sin²θ, σ_rθ = −σ0 sin θ cos θ (the traction on
  // the e_r face projected on e_θ), σ_zz = 0.
  const double s0 = 7e6;
  for (double deg = -180.0; deg <= 180.0; deg += 12.5) {
    const double t = deg * pi / 180.0;
    const CylindricalStressTensor c = to_cylindrical(StressTensor{s0, 0, 0, 0, 0, 0}, t);
    EXPECT_NEAR(c.rr, s0 * std::cos(t) * std::cos(t), 1e-6) << deg;
    EXPECT_NEAR(c.tt, s0 * std::sin(t) * std::sin(t), 1e-6) << deg;
    EXPECT_NEAR(c.rt, -s0 * std::sin(t) * std::cos(t), 1e-6) << deg;
    EXPECT_EQ(c.zz, 0.0);
    // Out-of-plane shear σ_xz = τ: σ_rz = τ cos θ, σ_θz = −τ sin θ.
    const CylindricalStressTensor d = to_cylindrical(StressTensor{0, 0, 0, 0, s0, 0}, t);
    EXPECT_NEAR(d.rz, s0 * std::cos(t), 1e-6);
    EXPECT_NEAR(d.tz, -s0 * std::sin(t), 1e-6);
  }
}

TEST(verificationMeasurement, RotationAgreesWithKirschFarFieldConvention) {
  // The measurement's σ_rθ and the Kirsch field's σ_rθ must share one sign convention (§8a):
  // the rotated remote stress equals the Kirsch field far from the hole.
  const KirschProblem p{40e6, 20e6, 30e6, 0.2, 1.0};
  for (double deg : {20.0, 45.0, 110.0, 200.0}) {
    const double t = deg * pi / 180.0;
    const CylindricalStressTensor c = to_cylindrical(StressTensor{p.sigma_H, p.sigma_h, p.sigma_v, 0, 0, 0}, t);
    const CylindricalStress k = kirsch_stress(p, 1e6, t);
    EXPECT_NEAR(c.rr, k.rr, 1e-2);
    EXPECT_NEAR(c.tt, k.tt, 1e-2);
    EXPECT_NEAR(c.rt, k.rt, 1e-2);
  }
}

// ------------------------------------------------------------------ partial volumes (§7.3) --

TEST(verificationMeasurement, SphereLensVolumeClosedForms) {
  const double r = 1.3;
  EXPECT_DOUBLE_EQ(sphere_lens_volume(4.0, r, 2.5), ball_volume(r));  // wholly inside
  EXPECT_DOUBLE_EQ(sphere_lens_volume(0.5, r, 0.3), ball_volume(0.5));  // region inside the ball
  EXPECT_EQ(sphere_lens_volume(4.0, r, 5.3), 0.0);
  // Equal spheres R at distance d: lens π (4R + d)(2R − d)² / 12.
  for (double d : {0.1, 0.9, 1.7, 2.5}) EXPECT_NEAR(sphere_lens_volume(r, r, d), pi * (4 * r + d) * std::pow(2 * r - d, 2) / 12, 1e-12);
  // A huge region is a plane: the cap of height h, π h² (3r − h)/3.
  const double big = 1e4;
  for (double h : {0.2, 1.0, 1.9}) EXPECT_NEAR(sphere_lens_volume(big, r, big + r - h), pi * h * h * (3 * r - h) / 3, 1e-3);
  // Continuous at both branch points.
  EXPECT_NEAR(sphere_lens_volume(4.0, r, 4.0 - r + 1e-9), ball_volume(r), 1e-7);
  EXPECT_NEAR(sphere_lens_volume(4.0, r, 4.0 + r - 1e-9), 0.0, 1e-7);
}

TEST(verificationMeasurement, ColumnPartitionOfOneBall) {
  // R = 1 mm on the δ = 0.1 mm lattice: cuts along lattice cell edges (multiples of δ) with the
  // centre on an edge, so the cut halves and quarters are exact by symmetry of the points.
  const double r = 1 * mm, delta = 0.1 * mm, v = ball_volume(r);
  const Region half = RectangleColumn{0.0, -1.0, 1.0, 1.0};
  EXPECT_NEAR(column_partial_volume(half, 0.0, 0.0, r, delta), 0.5 * v, 1e-12 * v);
  const Region quadrant = RectangleColumn{0.0, 0.0, 1.0, 1.0};
  EXPECT_NEAR(column_partial_volume(quadrant, 0.0, 0.0, r, delta), 0.25 * v, 1e-12 * v);
  const Region all = DiscColumn{0.0, 0.0, 1.0};
  EXPECT_NEAR(column_partial_volume(all, 0.0, 0.0, r, delta), v, 1e-12 * v);
  EXPECT_EQ(column_partial_volume(RectangleColumn{2 * mm, -1.0, 1.0, 1.0}, 0.0, 0.0, r, delta), 0.0);
  // A cap of height h = 0.5 mm behind the plane x = 0.5 mm (a cell edge): π h² (3R − h)/3,
  // up to the midpoint-rule error of the lattice (O(δ²/R²), well below 1 %).
  const double h = 0.5 * mm, cap = pi * h * h * (3 * r - h) / 3;
  EXPECT_NEAR(column_partial_volume(RectangleColumn{0.5 * mm, -1.0, 1.0, 1.0}, 0.0, 0.0, r, delta), cap, 0.01 * cap);
  // Ring and sector columns around the ball's centre axis hold all of it.
  EXPECT_NEAR(column_partial_volume(annular_ring({0.0, 0.0}, 0.0, 2 * mm), 0.0, 0.0, r, delta), v, 1e-12 * v);
  // Sector of 90° centred on +x, axis on the ball centre: a quarter (the lattice is symmetric
  // under the 90° rotations about a cell corner).
  EXPECT_NEAR(column_partial_volume(annular_sector({0.0, 0.0}, 0.0, 2 * mm, 45.0, 90.0), 0.0, 0.0, r, delta),
              0.25 * v, 1e-12 * v);
  // A ball smaller than the lattice spacing puts its whole volume on its centre's cell.
  EXPECT_DOUBLE_EQ(column_partial_volume(half, 0.03 * mm, 0.03 * mm, 0.01 * mm, delta), ball_volume(0.01 * mm));
}

TEST(verificationMeasurement, RegionAreasAndMembership) {
  EXPECT_NEAR(sphere_volume_or_column_area(annular_sector({0, 0}, 1.0, 2.0, 90.0, 15.0)), 15.0 / 360.0 * pi * 3.0,
              1e-12);
  EXPECT_NEAR(sphere_volume_or_column_area(annular_ring({0, 0}, 1.0, 2.0)), pi * 3.0, 1e-12);
  // Sector centred on 180°: θ = atan2 wraps at ±180°, both sides belong.
  const Region west = annular_sector({0, 0}, 1.0, 2.0, 180.0, 20.0);
  EXPECT_TRUE(contains(west, Vec3{-1.5, 0.1, 7.0}));
  EXPECT_TRUE(contains(west, Vec3{-1.5, -0.1, -7.0}));
  EXPECT_FALSE(contains(west, Vec3{1.5, 0.0, 0.0}));
  EXPECT_FALSE(contains(west, Vec3{-0.5, 0.0, 0.0}));
  // Half-open: adjacent rings share no point.
  EXPECT_TRUE(contains(annular_ring({0, 0}, 1.0, 2.0), Vec3{1.0, 0.0, 0.0}));
  EXPECT_FALSE(contains(annular_ring({0, 0}, 0.0, 1.0), Vec3{1.0, 0.0, 0.0}));
}

// Disc and ring membership is hypot(Δx, Δy) against the radii, decided from Δx² + Δy² away from a
// rim and by hypot only within 1e-9 R² of it. Points on each rim and up to 2 ulp of it inside or
// outside, at every angle, and at random must give hypot's answer.
TEST(verificationMeasurement, DiscAndRingMembershipIsHypotsAtTheRimAndEverywhere) {
  Random rng(11);
  for (const double radius : {3e-3, 1.0, 7.5e4}) {
    const double cx = 0.25 * radius, cy = -0.5 * radius;
    const DiscColumn disc{cx, cy, radius};
    const AnnularColumn ring = annular_ring({cx, cy}, 0.5 * radius, radius);
    int rim_points = 0, inside = 0;
    for (int k = 0; k < 20000; ++k) {
      const double theta = 2.0 * pi * rng.uniform();
      const double rim = k % 3 == 0 ? 0.5 * radius : radius;  // the ring's inner rim, or both outer ones
      double rho = rim;
      if (k % 2 == 0) {
        const int ulps = static_cast<int>(rng.uniform() * 5.0) - 2;  // −2 … 2 ulp of the rim
        for (int m = std::abs(ulps); m > 0; --m) rho = std::nextafter(rho, ulps < 0 ? 0.0 : 2.0 * radius);
      } else {
        rho = rim * (1.0 + 1e-8 * (2.0 * rng.uniform() - 1.0)) * (k % 4 == 1 ? 1.0 : 2.0 * rng.uniform());
      }
      const Vec3 x{cx + rho * std::cos(theta), cy + rho * std::sin(theta), 0.0};
      const double h = std::hypot(x.x - cx, x.y - cy);
      ASSERT_EQ(contains(disc, x), h < radius) << "R " << radius << ", point at " << rho / radius << " R";
      ASSERT_EQ(contains(ring, x), h >= 0.5 * radius && h < radius)
          << "R " << radius << ", point at " << rho / radius << " R";
      rim_points += std::abs(rho - rim) < 1e-8 * rim;
      inside += h < radius;
    }
    EXPECT_GT(rim_points, 10000);  // the rims' neighbourhood was sampled, on both sides
    EXPECT_GT(inside, 1000);
    EXPECT_LT(inside, 19000);
  }
}

// ------------------------------------------------------------------ lattice models ----------

/// Simple cubic lattice of n[k] balls of radius R per axis, spacing 2R − overlap[k], in a box of
/// six walls whose ball–wall overlap is overlap[k] too (a negative overlap is a gap). Ball–ball
/// and ball–wall normal stiffness are both 2 E_c R under the pfc4 convention (docs/model.md §1.2),
/// so every contact along axis k carries the same force: the model is in equilibrium.
struct Lattice {
  Simulation sim;
  Vec3 lo{}, hi{};
};

void build_lattice(Lattice& L, std::array<int, 3> n, double r, Vec3 overlap) {
  Simulation& sim = L.sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 1e8;
  sim.integration.local_damping = 0.7;
  for (int k = 0; k < 3; ++k) L.hi[k] = 2 * n[k] * r - (n[k] + 1) * overlap[k];
  sim.domain.lo = L.lo - Vec3{r, r, r};
  sim.domain.hi = L.hi + Vec3{r, r, r};
  dembreak::verification::add_box_walls(sim, L.lo, L.hi);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        ParticleInit p;
        const int idx[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) p.position[a] = (r - overlap[a]) + idx[a] * (2 * r - overlap[a]);
        p.radius = r;
        p.density = 2650.0;
        sim.particles.add(p);
      }
  sim.cycle_once();  // one force evaluation on the lattice (it does not move: forces balance)
}

TEST(verificationMeasurement, SimpleCubicPorosityInColumns) {
  // Touching simple cubic lattice, R = 1 mm: n = 1 − π/6 in any column whose cross-section spans
  // whole periods (2R) of the lattice, wherever it is placed (the solid fraction of a period does
  // not depend on its origin).
  Lattice L;
  const double r = 1 * mm;
  build_lattice(L, {6, 6, 2}, r, Vec3{0, 0, 0});
  const double expected = 1 - pi / 6;
  EXPECT_NEAR(specimen_height(L.sim), 4 * mm, 1e-15);
  // Aligned with the cells: the lattice points split exactly at the cell faces.
  const RegionMeasurement aligned = measure_region(L.sim, RectangleColumn{2 * mm, 2 * mm, 10 * mm, 8 * mm});
  EXPECT_NEAR(aligned.porosity, expected, 1e-12);
  EXPECT_EQ(aligned.particles, 4u * 3u * 2u);
  // Shifted by a fraction of a cell: exact in the continuum, the lattice partition's error only.
  const RegionMeasurement shifted =
      measure_region(L.sim, RectangleColumn{2.37 * mm, 1.61 * mm, 10.37 * mm, 9.61 * mm});
  EXPECT_NEAR(shifted.porosity, expected, 2e-3);
  // The measurement sees the platen separation as the height: same box with z-walls apart by 4 mm.
  EXPECT_NEAR(aligned.region_volume, 8 * mm * 6 * mm * 4 * mm, 1e-15);
}

TEST(verificationMeasurement, SphereRegionExactPartialVolumes) {
  // Region R_s = 2 mm at the origin; ball A (1 mm) at its centre, wholly inside; ball B (2 mm) at
  // 3.2 mm, cut by the region: the lens of two equal spheres, π (4R + d)(2R − d)²/12.
  const dembreak::verification::SingleThread one_thread;
  Simulation sim;
  sim.contact_law.linear.modulus = 1e8;
  sim.domain.lo = Vec3{-0.01, -0.01, -0.01};
  sim.domain.hi = Vec3{0.01, 0.01, 0.01};
  for (const auto& [x, r] : {std::pair{Vec3{0, 0, 0}, 1 * mm}, std::pair{Vec3{0, 3.2 * mm, 0}, 2 * mm}}) {
    ParticleInit p;
    p.position = x;
    p.radius = r;
    p.density = 2650.0;
    sim.particles.add(p);
  }
  sim.cycle_once();
  const double rs = 2 * mm, d = 3.2 * mm;
  const double solid = ball_volume(1 * mm) + pi * (4 * rs + d) * (2 * rs - d) * (2 * rs - d) / 12;
  const RegionMeasurement m = measure_region(sim, SphereRegion{Vec3{0, 0, 0}, rs});
  EXPECT_NEAR(m.solid_volume, solid, 1e-12 * solid);
  EXPECT_NEAR(m.porosity, 1 - solid / ball_volume(rs), 1e-12);
  EXPECT_EQ(m.particles, 1u);  // only A's centroid is inside
  EXPECT_EQ(m.contacts, 0u);
}

TEST(verificationMeasurement, LoveWeberStressOfCompressedLatticeEqualsWallStress) {
  // Compressed anisotropically by overlaps δ_k. Along axis k the contact lever arms sum per row
  // to (n_k − 1)(2R − δ_k) + 2(R − δ_k/2) = L_k + δ_k (the ball–wall contact point lies δ_k/2
  // outside the wall, docs/model.md §0.3), so §7.1 gives σ_kk = σ_wall,k (1 + δ_k/L_k) exactly,
  // with σ_wall = Σ F_n / A_w of docs/model.md §4.3. Off-diagonal terms vanish.
  const dembreak::verification::SingleThread one_thread;
  Lattice L;
  const double r = 1 * mm;
  const Vec3 delta{2e-6, 1e-6, 0.5e-6};
  build_lattice(L, {4, 3, 2}, r, delta);
  const Simulation& sim = L.sim;
  const RegionMeasurement m = measure_region(sim, RectangleColumn{L.lo.x, L.lo.y, L.hi.x, L.hi.y});
  EXPECT_EQ(m.particles, 24u);
  EXPECT_EQ(m.wall_contacts, 2u * (3 * 2 + 4 * 2 + 4 * 3));
  EXPECT_DOUBLE_EQ(m.coordination_number, 6.0);  // every ball touches a ball or wall on each side
  // The whole box: no lattice point of the partition falls outside it, so ΣV/(1 − n) = V_box.
  EXPECT_NEAR(m.porosity, 1 - 24 * ball_volume(r) / ((L.hi.x - L.lo.x) * (L.hi.y - L.lo.y) * (L.hi.z - L.lo.z)),
              1e-12);
  const double measured[3] = {m.stress.xx, m.stress.yy, m.stress.zz};
  const char* lower_wall[3] = {"xlo", "ylo", "zlo"};
  for (int k = 0; k < 3; ++k) {
    const double wall = sim.wall_stress(sim.wall_index(lower_wall[k]));
    const double length = L.hi[k] - L.lo[k];
    ASSERT_GT(wall, 0.0);
    EXPECT_NEAR(measured[k] / wall, 1.0, 1e-3) << "axis " << k;  // compression positive
    EXPECT_NEAR(measured[k], wall * (1 + delta[k] / length), 1e-9 * wall) << "axis " << k;
  }
  const double scale = m.stress.xx;
  EXPECT_NEAR(m.stress.xy, 0.0, 1e-9 * scale);
  EXPECT_NEAR(m.stress.xz, 0.0, 1e-9 * scale);
  EXPECT_NEAR(m.stress.yz, 0.0, 1e-9 * scale);
  // A sub-column of interior balls sees the same stress (up to its own porosity estimate).
  const RegionMeasurement inner = measure_region(sim, RectangleColumn{L.lo.x + 2 * mm, L.lo.y, L.lo.x + 6 * mm, L.hi.y});
  EXPECT_EQ(inner.particles, 12u);
  EXPECT_NEAR(inner.stress.xx / m.stress.xx, 1.0, 2e-3);
}

TEST(verificationMeasurement, PerParticleRotationInASectorOfAUniaxialLattice) {
  // Lattice compressed along x only (gaps along y and z): every ball's Love–Weber term is the
  // same c e_x⊗e_x, so rotating each term at its own θ_p (§7.2) gives σ_rr/σ_xx = ⟨cos²θ_p⟩,
  // σ_θθ/σ_xx = ⟨sin²θ_p⟩ and σ_rθ/σ_xx = −⟨sin θ_p cos θ_p⟩ over the balls of the region,
  // computed here from the ball positions alone.
  const dembreak::verification::SingleThread one_thread;
  Lattice L;
  const double r = 1 * mm;
  build_lattice(L, {8, 8, 1}, r, Vec3{2e-6, -1e-6, -1e-6});
  const VerticalAxis axis{0.5 * (L.lo.x + L.hi.x), 0.5 * (L.lo.y + L.hi.y)};
  const Region sector = annular_sector(axis, 1.5 * mm, 6 * mm, 30.0, 60.0);
  const RegionMeasurement m = measure_region(L.sim, sector);
  double c2 = 0, s2 = 0, sc = 0;
  std::size_t count = 0;
  for (const Vec3& x : L.sim.particles.position) {
    const double rho = std::hypot(x.x - axis.x, x.y - axis.y);
    const double theta = std::atan2(x.y - axis.y, x.x - axis.x);
    if (rho < 1.5 * mm || rho >= 6 * mm || theta < 0.0 || theta >= pi / 3) continue;
    c2 += std::cos(theta) * std::cos(theta);
    s2 += std::sin(theta) * std::sin(theta);
    sc += std::sin(theta) * std::cos(theta);
    ++count;
  }
  ASSERT_EQ(m.particles, count);
  ASSERT_GT(count, 3u);
  const double n = static_cast<double>(count);
  ASSERT_GT(m.stress.xx, 0.0);
  EXPECT_NEAR(m.stress.yy, 0.0, 1e-9 * m.stress.xx);
  EXPECT_NEAR(m.cylindrical_stress.rr / m.stress.xx, c2 / n, 1e-9);
  EXPECT_NEAR(m.cylindrical_stress.tt / m.stress.xx, s2 / n, 1e-9);
  EXPECT_NEAR(m.cylindrical_stress.rt / m.stress.xx, -sc / n, 1e-9);
  EXPECT_NEAR(m.cylindrical_stress.zz, 0.0, 1e-9 * m.stress.xx);
  EXPECT_EQ(m.axis.x, axis.x);
}

}  // namespace
