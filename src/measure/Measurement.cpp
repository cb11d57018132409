#include "measure/Measurement.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "engine/Simulation.h"

namespace dembreak {

namespace {
using Matrix3 = std::array<std::array<double, 3>, 3>;

/// Adds arm ⊗ force, the term (x_c − x_p)_i f_j of docs/model.md §7.1.
void add_dyad(Matrix3& m, const Vec3& arm, const Vec3& force) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] += arm[i] * force[j];
}

/// ½(m + mᵀ) scaled by `factor`.
StressTensor symmetric_part(const Matrix3& m, double factor) {
  return {factor * m[0][0],
          factor * m[1][1],
          factor * m[2][2],
          factor * 0.5 * (m[0][1] + m[1][0]),
          factor * 0.5 * (m[0][2] + m[2][0]),
          factor * 0.5 * (m[1][2] + m[2][1])};
}

void accumulate(CylindricalStressTensor& sum, const CylindricalStressTensor& t) {
  sum.rr += t.rr;
  sum.tt += t.tt;
  sum.zz += t.zz;
  sum.rt += t.rt;
  sum.rz += t.rz;
  sum.tz += t.tz;
}

void accumulate(StressTensor& sum, const StressTensor& t) {
  sum.xx += t.xx;
  sum.yy += t.yy;
  sum.zz += t.zz;
  sum.xy += t.xy;
  sum.xz += t.xz;
  sum.yz += t.yz;
}

}  // namespace

CylindricalStressTensor to_cylindrical(const StressTensor& s, double theta) {
  // docs/model.md §7.2.
  const double c = std::cos(theta), sn = std::sin(theta);
  CylindricalStressTensor t;
  t.rr = s.xx * c * c + s.yy * sn * sn + 2.0 * s.xy * sn * c;
  t.tt = s.xx * sn * sn + s.yy * c * c - 2.0 * s.xy * sn * c;
  t.rt = (s.yy - s.xx) * sn * c + s.xy * (c * c - sn * sn);
  t.zz = s.zz;
  t.rz = s.xz * c + s.yz * sn;
  t.tz = -s.xz * sn + s.yz * c;
  return t;
}

double specimen_height(const Simulation& sim) { return platen_separation(sim.walls, sim.domain); }

std::vector<double> local_column_porosity(const Simulation& sim, std::span<const std::uint32_t> slots,
                                          double column_radius, double spacing, ColumnSum method) {
  return local_column_porosity(sim.particles, sim.domain, specimen_height(sim), slots, column_radius, spacing, method);
}

LateralExtent lateral_extent(const Simulation& sim) {
  std::array<double, 4> planar{NAN, NAN, NAN, NAN};
  std::array<double, 4> fallback{sim.domain.lo.x, sim.domain.lo.y, sim.domain.hi.x, sim.domain.hi.y};
  for (const auto& w : sim.walls) {
    if (w.is_plane()) {
      for (int k = 0; k < 2; ++k) {
        if (w.normal[k] > 1.0 - 1e-12) planar[static_cast<std::size_t>(k)] = w.point[k];
        if (w.normal[k] < -1.0 + 1e-12) planar[static_cast<std::size_t>(k + 2)] = w.point[k];
      }
    } else if (w.inside && std::abs(w.normal.z) > 1.0 - 1e-12) {
      fallback = {w.point.x - w.radius, w.point.y - w.radius, w.point.x + w.radius, w.point.y + w.radius};
    }
  }
  LateralExtent e;
  e.planar_walls = true;
  for (std::size_t k = 0; k < 4; ++k) {
    e.box[k] = std::isnan(planar[k]) ? fallback[k] : planar[k];
    e.planar_walls = e.planar_walls && !std::isnan(planar[k]);
  }
  return e;
}

RegionMeasurement measure_region(const Simulation& sim, const Region& region, const MeasureSettings& settings) {
  if (!(settings.lattice_spacing > 0.0)) throw std::invalid_argument("measure_region: lattice spacing must be > 0");
  const ParticleStore& p = sim.particles;
  const std::size_t np = p.size();
  const bool column = is_column(region);
  const Vec3 ref = reference_point(region);

  RegionMeasurement m;
  if (settings.axis)
    m.axis = *settings.axis;
  else if (const auto* a = std::get_if<AnnularColumn>(&region))
    m.axis = a->axis;
  else
    m.axis = {0.5 * (sim.domain.lo.x + sim.domain.hi.x), 0.5 * (sim.domain.lo.y + sim.domain.hi.y)};

  // Positions as seen from the region: the periodic image nearest its reference point.
  auto image = [&](const Vec3& x) {
    Vec3 d = x - ref;
    sim.domain.minimum_image(d);
    return ref + d;
  };

  // Porosity (§7.3) from every particle reaching into the region; S is the centroid set (§7.1).
  constexpr std::uint32_t not_in_s = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> member(np, not_in_s);
  std::vector<std::uint32_t> members;
  double volume_of_s = 0.0;
  const auto* sphere = std::get_if<SphereRegion>(&region);
  for (std::size_t i = 0; i < np; ++i) {
    const Vec3 x = image(p.position[i]);
    const double r = p.radius[i];
    m.solid_volume += sphere ? sphere_lens_volume(sphere->radius, r, norm(x - sphere->centre))
                             : column_partial_volume(region, x.x, x.y, r, settings.lattice_spacing);
    if (contains(region, x)) {
      member[i] = static_cast<std::uint32_t>(members.size());
      members.push_back(static_cast<std::uint32_t>(i));
      volume_of_s += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
  }
  m.region_volume = sphere_volume_or_column_area(region) * (column ? specimen_height(sim) : 1.0);
  m.porosity = 1.0 - m.solid_volume / m.region_volume;
  m.particles = members.size();

  // Σ_c (x_c − x_p) ⊗ f_{c→p} per particle of S (§7.1), with the contact point of §0.3.
  std::vector<Matrix3> moment(members.size(), Matrix3{});
  const ContactStore& cs = sim.contacts;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    const std::uint32_t a = cs.a[c], b = cs.b[c];
    if (member[a] == not_in_s && member[b] == not_in_s) continue;
    const bool active = (cs.state[c] & bits(ContactState::touching)) != 0 || cs.bond[c] >= 0;
    if (!active) continue;
    Vec3 d = p.position[b] - p.position[a];
    sim.domain.minimum_image(d);
    const double dist = norm(d);
    const Vec3 n = d / dist;
    const double overlap = p.radius[a] + p.radius[b] - dist;
    const Vec3& force_on_b = cs.force_on_b[c];
    if (cs.bond[c] < 0 && (cs.state[c] & bits(ContactState::touching)) != 0) {
      const std::size_t ends = (member[a] != not_in_s ? 1u : 0u) + (member[b] != not_in_s ? 1u : 0u);
      m.frictional_contacts += ends;
      if ((cs.state[c] & bits(ContactState::sliding)) != 0) m.sliding_contacts += ends;
    }
    // x_c − x_A = (R_A − U_n/2) n, f on A = −F; x_c − x_B = −(R_B − U_n/2) n, f on B = F.
    if (member[a] != not_in_s) {
      add_dyad(moment[member[a]], (p.radius[a] - 0.5 * overlap) * n, -force_on_b);
      ++m.contacts;
    }
    if (member[b] != not_in_s) {
      add_dyad(moment[member[b]], -(p.radius[b] - 0.5 * overlap) * n, force_on_b);
      ++m.contacts;
    }
  }
  for (const auto& wall : sim.walls)
    for (const auto& wc : wall.contacts) {
      if (member[wc.slot] == not_in_s || !(wc.kn > 0.0)) continue;
      // The wall is A with n = its contact normal into the ball: x_c − x_ball = −(R − U_n/2) n (§0.3).
      const double r = p.radius[wc.slot];
      const double overlap = r - wall.distance(p.position[wc.slot]);
      add_dyad(moment[member[wc.slot]], -(r - 0.5 * overlap) * wall.contact_normal(p.position[wc.slot]),
               wc.force_on_ball);
      ++m.contacts;
      ++m.wall_contacts;
    }
  m.sliding_fraction = m.frictional_contacts > 0 ? static_cast<double>(m.sliding_contacts) /
                                                        static_cast<double>(m.frictional_contacts)
                                                  : 0.0;
  m.coordination_number = members.empty() ? 0.0 : static_cast<double>(m.contacts) / static_cast<double>(members.size());
  if (members.empty()) return m;

  // σ = −(1 − n)/ΣV_p · Σ_p Σ_c (x_c − x_p) ⊗ f, symmetrised (§7.1). Each particle's term is
  // rotated at its own θ before summing for the cylindrical components (§7.2); rotation and
  // symmetrisation commute, so the Cartesian sum stays consistent with it.
  const double factor = -(1.0 - m.porosity) / volume_of_s;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const StressTensor term = symmetric_part(moment[k], factor);
    const Vec3 x = image(p.position[members[k]]);
    accumulate(m.stress, term);
    accumulate(m.cylindrical_stress, to_cylindrical(term, std::atan2(x.y - m.axis.y, x.x - m.axis.x)));
  }
  return m;
}

}  // namespace dembreak
