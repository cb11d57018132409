// VTK output: the per-particle Love–Weber stress against the region average of src/measure
// (docs/model.md §7.1), the pieces' point, cell and array counts, and the binary encoding decoded
// here (appended raw data, zlib blocks as vtkZLibDataCompressor writes them) against the values.
// tests/regression/check_vtk_output.py reads a run's files with VTK's own reader.
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <string>

#include <zlib.h>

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

/// Little-endian UInt64 at `at`.
std::uint64_t read_u64(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int k = 7; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(s.at(at + static_cast<std::size_t>(k)));
  return v;
}

/// The bytes of the first appended array named `name` of a binary piece, inflated if compressed.
std::string appended_bytes(const std::string& xml, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(xml, m, std::regex("Name=\"" + name + "\"[^>]*offset=\"([0-9]+)\"")))
    throw std::runtime_error("no appended array " + name);
  const std::size_t data = xml.find('_', xml.find("<AppendedData encoding=\"raw\">")) + 1;
  std::size_t at = data + std::stoull(m[1].str());
  if (xml.find("compressor=\"vtkZLibDataCompressor\"") == std::string::npos) return xml.substr(at + 8, read_u64(xml, at));
  const std::uint64_t blocks = read_u64(xml, at), block = read_u64(xml, at + 8), last = read_u64(xml, at + 16);
  std::size_t packed = at + 24 + 8 * blocks;
  std::string out;
  for (std::uint64_t k = 0; k < blocks; ++k) {
    const std::uint64_t size = read_u64(xml, at + 24 + 8 * k);
    uLongf length = (k + 1 == blocks && last > 0) ? last : block;
    std::string raw(length, '\0');
    EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(raw.data()), &length,
                         reinterpret_cast<const Bytef*>(xml.data() + packed), size),
              Z_OK);
    out += raw.substr(0, length);
    packed += size;
  }
  return out;
}

std::vector<double> as_doubles(const std::string& bytes) {
  std::vector<double> v(bytes.size() / 8);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = std::bit_cast<double>(read_u64(bytes, 8 * k));
  return v;
}

TEST(verificationVtk, BinaryPiecesHoldTheExactValues) {
  const verification::SingleThread one_thread;
  const Simulation sim = compressed_lattice({2e-6, 1e-6, 0.5e-6});
  const vtk::PolyData p = vtk::particles_polydata(sim, {});
  const vtk::PolyData w = vtk::walls_polydata(sim, 16);
  for (const bool compress : {false, true}) {
    const std::string xml = vtk::polydata_xml(p, {true, compress});
    EXPECT_EQ(xml.find("format=\"ascii\""), std::string::npos);
    EXPECT_EQ(xml.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos, compress);
    EXPECT_EQ(as_doubles(appended_bytes(xml, "radius")), p.point_data[1].values);
    EXPECT_EQ(as_doubles(appended_bytes(xml, "stress")), p.point_data[7].values) << "Float64 as stored";
    const std::vector<double> points = as_doubles(appended_bytes(xml, "Points"));
    ASSERT_EQ(points.size(), 3 * p.points.size());
    EXPECT_EQ(points[3 * 5 + 1], p.points[5].y);
    const std::string ids = appended_bytes(xml, "id");
    EXPECT_EQ(read_u64(ids, 8 * 23), 23u) << "Int64";
    const std::string offsets = appended_bytes(xml, "offsets");
    EXPECT_EQ(read_u64(offsets, 8 * 23), 24u) << "one vertex per point, offsets end at 24";
    // An array of several 32 KiB blocks (3000 points × 24 B), the last one partial.
    vtk::PolyData big;
    big.points.resize(3000);
    for (std::size_t k = 0; k < big.points.size(); ++k) {
      const double x = static_cast<double>(k);
      big.points[k] = Vec3{x, 0.5 / (x + 1.0), -2.0 * x};
    }
    EXPECT_EQ(as_doubles(appended_bytes(vtk::polydata_xml(big, {true, compress}), "Points")).at(3 * 2999 + 1),
              0.5 / 3000);
    // The wall names as VTK writes a string array: each name followed by a NUL.
    const std::string names = appended_bytes(vtk::polydata_xml(w, {true, compress}), "wall_name");
    EXPECT_EQ(names, std::string("xlo\0xhi\0ylo\0yhi\0zlo\0zhi\0", 24));
  }
  // ASCII: 9 digits, the names as their bytes.
  const std::string ascii = vtk::polydata_xml(w, {false, false});
  EXPECT_NE(ascii.find("<Array type=\"String\" Name=\"wall_name\" NumberOfTuples=\"6\" format=\"ascii\">"),
            std::string::npos);
  EXPECT_NE(ascii.find("120 108 111 0 "), std::string::npos) << "xlo";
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
