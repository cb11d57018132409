// Force tables of the `forces` stage (docs/user-guide.md) against closed forms, read back from the
// CSV text:
// - a bonded pair of equal balls (R, λ̄) pulled apart along n at v while spinning oppositely,
//   ω_B = −ω_A = ω_n n + ω_t t (t ⊥ n): the centres move along n only and the mean spin is zero, so
//   the contact plane does not turn and after N cycles of Δt the bond carries exactly (§2.3)
//     F̄_n = −k̄_n Ā v N Δt,  M̄_t = −k̄_s J̄ 2ω_n N Δt,  M̄_b = −k̄_n Ī 2ω_t N Δt t,  F̄_s = 0
//   (equal radii: the contact point lies midway and the spins make no tangential slip), with
//   σ̄_max = −F̄_n/Ā + β|M̄_b|R̄/Ī and τ̄_max = β|M̄_t|R̄/J̄ (§2.4), Ā = πR̄², Ī = πR̄⁴/4, J̄ = 2Ī,
//   k̄_n = Ē_c/2R, k̄_s = k̄_n/κ̄ (§2.1–2.2); its contact row carries the bond's force and no
//   contact-law force (the balls are apart);
// - two balls held in a plane wall at overlaps U_k carry F_n = K_n U_k with K_n = 2 E_c R (the pfc4
//   wall of §1.2), and the wall's rows sum to minus the wall's resultant force.
// Tolerance 1e-9 relative (sums of N equal increments round at ~N·1e-16); every value is also read
// back bit-exactly (17 significant digits).
//
// Suite names start with "verification" so that `ctest -R verification` selects them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bond_helpers.h"
#include "engine/Simulation.h"
#include "stage/VtkOutput.h"
#include "verification_helpers.h"

namespace {

using namespace dembreak;
using namespace dembreak::verification;

/// The fields of one CSV line (RFC 4180 quoting: "a, b" and "" inside quotes).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted && c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
      fields.back() += '"';
      ++k;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

/// The rows of a CSV table, each as column name → text.
std::vector<std::map<std::string, std::string>> parse_csv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split_csv(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = split_csv(line);
    EXPECT_EQ(fields.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < std::min(fields.size(), header.size()); ++k) row[header[k]] = fields[k];
    rows.push_back(std::move(row));
  }
  return rows;
}

double value(const std::map<std::string, std::string>& row, const std::string& column) {
  const auto it = row.find(column);
  EXPECT_NE(it, row.end()) << column;
  return it == row.end() ? std::nan("") : std::stod(it->second);
}

Vec3 vector(const std::map<std::string, std::string>& row, const std::string& x, const std::string& y,
            const std::string& z) {
  return {value(row, x), value(row, y), value(row, z)};
}

void expect_close(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, 1e-9 * std::abs(want)) << what;
}

TEST(verificationForceOutput, BondedPairTableMatchesTheClosedForm) {
  const SingleThread one_thread;
  constexpr double r = 1e-3, lambda = 0.7, cement = 20e9, kappa = 2.5, v = 1e-3, wn = 3.0, wt = 2.0;
  constexpr double gap = 1e-9, dt = 1e-8;
  constexpr int steps = 100;
  const Vec3 n = unit(Vec3{0.3, -1.0, 0.6});
  const Vec3 t = perpendicular(n);
  Simulation sim;
  PairSpec ps;
  ps.radius = r;
  ps.gap = gap;
  ps.normal = n;
  ps.timestep = dt;
  ASSERT_EQ(build_bonded_pair(sim, ps, constant_bond(cement, kappa, lambda, 1e15, 1e15)).installed, 1u);
  velocity_of(sim, 1) = v * n;
  spin_of(sim, 0) = -(wn * n + wt * t);
  spin_of(sim, 1) = wn * n + wt * t;
  sim.cycle(steps);
  ASSERT_EQ(sim.bonds.bond(0).state, BondState::intact);

  const BondConstants bc = BondConstants::of(r, r, lambda, cement, kappa);
  const double fn = -bc.kn * bc.area * v * steps * dt;
  const double mt = -bc.ks * bc.polar * 2.0 * wn * steps * dt;
  const Vec3 mb = (-bc.kn * bc.inertia * 2.0 * wt * steps * dt) * t;
  const double sigma = -fn / bc.area + norm(mb) * bc.rbar / bc.inertia;
  const double tau = std::abs(mt) * bc.rbar / bc.polar;

  const auto bonds = parse_csv(bonds_csv(sim));
  ASSERT_EQ(bonds.size(), 1u);
  const auto& b = bonds[0];
  EXPECT_EQ(b.at("id_a"), "0");
  EXPECT_EQ(b.at("id_b"), "1");
  EXPECT_EQ(b.at("state"), "intact");
  expect_close(value(b, "radius_m"), bc.rbar, "R̄");
  expect_close(value(b, "fn_N"), fn, "F̄_n");
  EXPECT_LT(value(b, "fn_N"), 0.0) << "pulled apart: tension, F̄_n < 0 (docs/model.md §0.2)";
  EXPECT_LE(value(b, "fs_N"), 1e-12 * std::abs(fn));
  expect_close(value(b, "mt_Nm"), mt, "M̄_t");
  const Vec3 mt_vector = vector(b, "mtx_Nm", "mty_Nm", "mtz_Nm");
  const Vec3 mb_vector = vector(b, "mbx_Nm", "mby_Nm", "mbz_Nm");
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(mt_vector[k], mt * n[k], 1e-9 * std::abs(mt)) << "M̄_t n, component " << k;
    EXPECT_NEAR(mb_vector[k], mb[k], 1e-9 * norm(mb)) << "M̄_b, component " << k;
  }
  expect_close(value(b, "mb_Nm"), norm(mb), "|M̄_b|");
  expect_close(value(b, "sigma_max_Pa"), sigma, "σ̄_max");
  expect_close(value(b, "tau_max_Pa"), tau, "τ̄_max");
  EXPECT_EQ(value(b, "tensile_strength_Pa"), 1e15);
  // 17 significant digits: the engine's values come back bit for bit.
  const ParallelBond& stored = sim.bonds.bond(0);
  EXPECT_EQ(value(b, "fn_N"), stored.fn);
  EXPECT_EQ(value(b, "mt_Nm"), stored.mt);
  EXPECT_EQ(mb_vector.x, stored.mb.x);
  EXPECT_EQ(value(b, "radius_m"), stored.radius);

  const auto contacts = parse_csv(contacts_csv(sim));
  ASSERT_EQ(contacts.size(), 1u) << "the bonded pair, apart, is the one contact";
  const auto& c = contacts[0];
  EXPECT_EQ(c.at("wall"), "");
  EXPECT_EQ(c.at("bonded"), "1");
  EXPECT_EQ(value(c, "fn_N"), 0.0) << "apart: no contact-law force";
  // Gap at installation plus the separation, as a negative overlap.
  EXPECT_NEAR(value(c, "overlap_m"), -(gap + v * steps * dt), 1e-6 * gap);
  const Vec3 f = vector(c, "fx_N", "fy_N", "fz_N");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f[k], fn * n[k], 1e-9 * std::abs(fn)) << "B receives F̄_n n, component " << k;
  const Vec3 normal = vector(c, "nx", "ny", "nz");
  EXPECT_NEAR(dot(normal, n), 1.0, 1e-12);
  const Vec3 branch = vector(c, "branch_x_m", "branch_y_m", "branch_z_m");
  EXPECT_NEAR(norm(branch), 2.0 * r + gap + v * steps * dt, 1e-15);
}

TEST(verificationForceOutput, WallContactsCarryTheLinearForceAndSumToTheWall) {
  const SingleThread one_thread;
  constexpr double r = 1e-3, modulus = 7e9;
  const double overlaps[2] = {1e-6, 2.5e-6};
  Simulation sim;
  sim.contact_law.linear.convention = StiffnessConvention::pfc4;
  sim.contact_law.linear.modulus = modulus;
  sim.integration.local_damping = 0.0;
  sim.integration.fixed_timestep = 1e-8;
  sim.domain.lo = Vec3{-0.01, -0.01, -0.01};
  sim.domain.hi = Vec3{0.01, 0.01, 0.01};
  sim.walls.emplace_back("floor, lower", Vec3{0, 0, -1e-3}, Vec3{0, 0, 1});
  for (int k = 0; k < 2; ++k) {
    ParticleInit p;
    p.radius = r;
    p.density = 2650.0;
    p.flags = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
    p.position = Vec3{3e-3 * k, 0.0, -1e-3 + r - overlaps[k]};
    sim.particles.add(p);
  }
  sim.cycle_once();

  const auto rows = parse_csv(contacts_csv(sim));
  ASSERT_EQ(rows.size(), 2u);
  Vec3 on_wall{};
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("id_a"), "");
    EXPECT_EQ(row.at("wall"), "floor, lower") << "a name with a comma, quoted";
    const int k = std::stoi(row.at("id_b"));
    // K_n = 2 E_c R for the pfc4 wall (docs/model.md §1.2).
    expect_close(value(row, "fn_N"), 2.0 * modulus * r * overlaps[k], "F_n = K_n U_n");
    expect_close(value(row, "overlap_m"), overlaps[k], "U_n");
    expect_close(value(row, "fnz_N"), value(row, "fn_N"), "along the wall normal");
    EXPECT_NEAR(value(row, "zc_m"), -1e-3 - 0.5 * overlaps[k], 1e-15) << "x_c midway in the overlap (§0.3)";
    EXPECT_NEAR(value(row, "branch_z_m"), r - 0.5 * overlaps[k], 1e-15);
    on_wall -= vector(row, "fx_N", "fy_N", "fz_N");
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(on_wall[k], sim.walls[0].force[k], 1e-12 * norm(sim.walls[0].force));
  EXPECT_EQ(on_wall.z, sim.walls[0].force.z);
}

}  // namespace
