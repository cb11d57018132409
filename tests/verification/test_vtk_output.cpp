// VTK output: the per-particle Love–Weber stress against the region average of src/measure
// (docs/model.md §7.1), and the pieces' point, cell and array counts.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "engine/Simulation.h"
#include "measure/Measurement.h"
#include "verification_helpers.h"
#include "vtk/VtkSnapshot.h"
#include "vtk/VtkWriter.h"

namespace {

using namespace dembreak;
constexpr double mm = 1e-3;

/// Simple cubic lattice of 4 × 3 × 2 balls (R = 1 mm) overlapping its neighbours and the six
/// box walls by δ_k along axis k, after one force evaluation: anisotropically compressed.
Simulation compressed_lattice(Vec3 delta) {
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = 1e8;
  const int n[3] = {4, 3, 2};
  const double r = 1 * mm;
  Vec3 hi{};
  for (int k = 0; k < 3; ++k) hi[k] = 2 * n[k] * r - (n[k] + 1) * delta[k];
  sim.domain.lo = Vec3{-r, -r, -r};
  sim.domain.hi = hi + Vec3{r, r, r};
  verification::add_box_walls(sim, Vec3{}, hi);
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        ParticleInit p;
        const int idx[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) p.position[a] = (r - delta[a]) + idx[a] * (2 * r - delta[a]);
        p.radius = r;
        p.density = 2650.0;
        sim.particles.add(p);
      }
  sim.cycle_once();
  return sim;
}

TEST(verificationVtk, ParticleStressesSumToTheRegionAverage) {
  // measure_region scales Σ_p Σ_c (x_c − x_p) ⊗ f by −(1 − n)/Σ V_p; the per-particle stresses
  // carry −1/V_p each, so (1 − n)/ΣV_p · Σ V_p σ_p must give the region's stress exactly.
  const verification::SingleThread one_thread;
  const Simulation sim = compressed_lattice({2e-6, 1e-6, 0.5e-6});
  const auto stresses = vtk::particle_stresses(sim);
  ASSERT_EQ(stresses.size(), sim.particles.size());
  double lo_x = 1e9, hi_x = -1e9;
  for (const auto& w : sim.walls) {
    if (w.name == "xlo") lo_x = w.point.x;
    if (w.name == "xhi") hi_x = w.point.x;
  }
  // A column holding the middle two x-layers of balls, and the whole box.
  for (const auto& [x0, x1] : {std::pair{lo_x + 2 * mm, lo_x + 6 * mm}, std::pair{lo_x, hi_x}}) {
    const RegionMeasurement m = measure_region(sim, RectangleColumn{x0, -1.0, x1, 1.0});
    StressTensor sum{};
    double volume = 0.0;
    for (std::size_t i = 0; i < sim.particles.size(); ++i) {
      const double x = sim.particles.position[i].x;
      if (!(x >= x0 && x < x1)) continue;
      const double v = 4.0 / 3.0 * std::numbers::pi * std::pow(sim.particles.radius[i], 3);
      sum.xx += v * stresses[i].xx, sum.yy += v * stresses[i].yy, sum.zz += v * stresses[i].zz;
      sum.xy += v * stresses[i].xy, sum.xz += v * stresses[i].xz, sum.yz += v * stresses[i].yz;
      volume += v;
    }
    const double f = (1.0 - m.porosity) / volume;
    EXPECT_NEAR(f * sum.xx, m.stress.xx, 1e-9 * m.stress.xx);
    EXPECT_NEAR(f * sum.yy, m.stress.yy, 1e-9 * m.stress.xx);
    EXPECT_NEAR(f * sum.zz, m.stress.zz, 1e-9 * m.stress.xx);
    EXPECT_NEAR(f * sum.xy, m.stress.xy, 1e-9 * m.stress.xx);
  }
  // Compression positive: every ball is squeezed along every axis, most along x (largest δ).
  for (const auto& s : stresses) {
    EXPECT_GT(s.xx, 0.0);
    EXPECT_GT(s.yy, 0.0);
    EXPECT_GT(s.zz, 0.0);
    EXPECT_GT(s.xx, s.zz);
  }
}

TEST(verificationVtk, PiecesHoldOnePointPerParticleAndOneQuadPerPlane) {
  const verification::SingleThread one_thread;
  Simulation sim = compressed_lattice({1e-6, 1e-6, 1e-6});
  const vtk::PolyData p = vtk::particles_polydata(sim, {});
  EXPECT_EQ(p.points.size(), 24u);
  EXPECT_EQ(p.verts.size(), 24u);
  ASSERT_EQ(p.point_data.size(), 8u);
  EXPECT_EQ(p.point_data[7].name, "stress");
  EXPECT_EQ(p.point_data[7].values.size(), 9u * 24u);
  EXPECT_EQ(p.point_data[6].name, "contact_radius");
  EXPECT_EQ(p.point_data[6].values, p.point_data[1].values) << "nothing crushed: the contact radius is the radius";
  const std::string xml = vtk::polydata_xml(p);
  EXPECT_NE(xml.find("NumberOfPoints=\"24\""), std::string::npos);
  EXPECT_NE(xml.find("Name=\"stiffness_factor\""), std::string::npos);
  EXPECT_NE(xml.find("Name=\"contact_radius\""), std::string::npos);
  // Six box planes: quads spanning the particles' box; a cylinder adds `segments` quads.
  sim.walls.push_back(Wall::cylinder("core", Vec3{4 * mm, 3 * mm, 0}, Vec3{0, 0, 1}, 0.5 * mm, false));
  const vtk::PolyData w = vtk::walls_polydata(sim, 16);
  EXPECT_EQ(w.polys.size(), 6u + 16u);
  EXPECT_EQ(w.points.size(), 24u + 32u);
  // The zlo quad lies in its plane and spans the balls in x and y.
  double x_min = 1e9, x_max = -1e9;
  for (int k = 0; k < 4; ++k) {
    const Vec3& q = w.points[static_cast<std::size_t>(4 * 4 + k)];  // walls: xlo xhi ylo yhi zlo zhi
    EXPECT_NEAR(q.z, sim.walls[4].point.z, 1e-15);
    x_min = std::min(x_min, q.x), x_max = std::max(x_max, q.x);
  }
  EXPECT_NEAR(x_max - x_min, 8 * mm - 3e-6, 1e-9);
  // An array of the wrong size is refused.
  vtk::PolyData bad = p;
  bad.point_data[1].values.pop_back();
  EXPECT_THROW((void)vtk::polydata_xml(bad), std::logic_error);
}

TEST(verificationVtk, CollectionRoundTrip) {
  const std::vector<vtk::CollectionEntry> e{{0.125, 0, "vtk/a_particles.vtp"}, {1.0 / 3.0, 2, "vtk/b_walls.vtp"}};
  const auto path = std::filesystem::temp_directory_path() / "dembreak_test_collection.pvd";
  {
    std::ofstream(path) << vtk::collection_xml(e);
  }
  const auto back = vtk::read_collection(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].time, 1.0 / 3.0);  // 17 digits: exact
  EXPECT_EQ(back[1].part, 2);
  EXPECT_EQ(back[1].file, "vtk/b_walls.vtp");
  std::filesystem::remove(path);
}

}  // namespace
