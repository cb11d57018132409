#include "vtk/VtkSnapshot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "measure/ContactForces.h"

namespace dembreak::vtk {

namespace {
using Matrix3 = std::array<std::array<double, 3>, 3>;

void add_dyad(Matrix3& m, const Vec3& arm, const Vec3& force) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] += arm[i] * force[j];
}

/// Box of the particles' spheres, or the domain without particles.
std::array<Vec3, 2> particle_box(const Simulation& sim) {
  const auto& p = sim.particles;
  if (p.empty()) return {sim.domain.lo, sim.domain.hi};
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi = -1.0 * lo;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p.position[i][k] - p.radius[i]);
      hi[k] = std::max(hi[k], p.position[i][k] + p.radius[i]);
    }
  return {lo, hi};
}

/// The names the `wall` index arrays refer to, in wall order.
StringArray wall_names(const Simulation& sim) {
  StringArray names{"wall_name", {}};
  for (const Wall& w : sim.walls) names.values.push_back(w.name);
  return names;
}
}  // namespace

std::vector<StressTensor> particle_stresses(const Simulation& sim) {
  const ParticleStore& p = sim.particles;
  std::vector<Matrix3> moment(p.size(), Matrix3{});
  const ContactStore& cs = sim.contacts;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    const bool active = (cs.state[c] & bits(ContactState::touching)) != 0 || cs.bond[c] >= 0;
    if (!active) continue;
    const std::uint32_t a = cs.a[c], b = cs.b[c];
    Vec3 d = p.position[b] - p.position[a];
    sim.domain.minimum_image(d);
    const double dist = norm(d);
    const Vec3 n = d / dist;
    const double overlap = p.radius[a] + p.radius[b] - dist;
    // x_c − x_A = (R_A − U_n/2) n, f on A = −F; x_c − x_B = −(R_B − U_n/2) n, f on B = F (§0.3).
    add_dyad(moment[a], (p.radius[a] - 0.5 * overlap) * n, -1.0 * cs.force_on_b[c]);
    add_dyad(moment[b], -(p.radius[b] - 0.5 * overlap) * n, cs.force_on_b[c]);
  }
  for (const auto& wall : sim.walls)
    for (const auto& wc : wall.contacts) {
      if (!(wc.kn > 0.0)) continue;
      const double r = p.radius[wc.slot];
      const double overlap = r - wall.distance(p.position[wc.slot]);
      add_dyad(moment[wc.slot], -(r - 0.5 * overlap) * wall.contact_normal(p.position[wc.slot]), wc.force_on_ball);
    }
  std::vector<StressTensor> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double f = -1.0 / (4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i]);
    const Matrix3& m = moment[i];
    out[i] = {f * m[0][0], f * m[1][1], f * m[2][2], f * 0.5 * (m[0][1] + m[1][0]), f * 0.5 * (m[0][2] + m[2][0]),
              f * 0.5 * (m[1][2] + m[2][1])};
  }
  return out;
}

PolyData particles_polydata(const Simulation& sim, const std::vector<std::uint8_t>& crushed) {
  const ParticleStore& p = sim.particles;
  const std::size_t n = p.size();
  PolyData d;
  d.points = p.position;
  d.verts.reserve(n);
  for (std::size_t i = 0; i < n; ++i) d.verts.push_back({i});
  DataArray id{"id", 1, true, {}}, radius{"radius", 1, false, {}}, velocity{"velocity", 3, false, {}},
      spin{"angular_velocity", 3, false, {}}, stiffness{"stiffness_factor", 1, false, {}},
      crush{"crushed", 1, true, {}}, contact_radius{"contact_radius", 1, false, {}}, stress{"stress", 9, false, {}};
  const std::vector<StressTensor> s = particle_stresses(sim);
  for (std::size_t i = 0; i < n; ++i) {
    id.values.push_back(static_cast<double>(p.id[i]));
    radius.values.push_back(p.radius[i]);
    for (int k = 0; k < 3; ++k) velocity.values.push_back(p.velocity[i][k]);
    for (int k = 0; k < 3; ++k) spin.values.push_back(p.angular_velocity[i][k]);
    stiffness.values.push_back(p.stiffness_factor[i]);
    crush.values.push_back(i < crushed.size() && crushed[i] ? 1.0 : 0.0);
    contact_radius.values.push_back(p.radius[i] * p.contact_radius_factor[i]);
    const StressTensor& t = s[i];
    for (const double v : {t.xx, t.xy, t.xz, t.xy, t.yy, t.yz, t.xz, t.yz, t.zz}) stress.values.push_back(v);
  }
  d.point_data = {id, radius, velocity, spin, stiffness, crush, contact_radius, stress};
  return d;
}

PolyData bonds_polydata(const Simulation& sim) {
  PolyData d;
  DataArray state{"state", 1, true, {}}, step{"step", 1, true, {}}, radius{"bond_radius", 1, false, {}},
      fn{"fn", 1, false, {}}, shear{"shear_force", 3, false, {}}, twist{"twisting_moment", 3, false, {}},
      bend{"bending_moment", 3, false, {}}, sigma{"sigma_max", 1, false, {}}, tau{"tau_max", 1, false, {}};
  const auto push = [](DataArray& a, const Vec3& v) { a.values.insert(a.values.end(), {v.x, v.y, v.z}); };
  // A failure's bond by its pair (the last bond of that pair: a later bond stage may bond it again).
  std::unordered_map<std::uint64_t, double> radius_of;
  for (std::size_t k = 0; k < sim.bonds.size(); ++k) radius_of[pair_key(sim.bonds.id_a[k], sim.bonds.id_b[k])] = sim.bonds.radius[k];
  // Vertices first: VTK orders cell data verts, then lines.
  for (const BondBreak& e : sim.bonds.breaks) {
    d.verts.push_back({d.points.size()});
    d.points.push_back(e.point);
    state.values.push_back(e.mode == BondState::broken_tension ? 1.0 : 2.0);
    step.values.push_back(static_cast<double>(reported_step(e.step)));
    const auto r = radius_of.find(pair_key(e.id_a, e.id_b));
    radius.values.push_back(r == radius_of.end() ? 0.0 : r->second);
    fn.values.push_back(0.0);
    for (DataArray* a : {&shear, &twist, &bend}) push(*a, Vec3{});
    sigma.values.push_back(e.sigma_max);
    tau.values.push_back(e.tau_max);
  }
  for (const BondForceRecord& b : bond_forces(sim)) {
    if (b.state != BondState::intact || !b.located) continue;
    // Across a periodic boundary the line runs to the nearest image.
    d.lines.push_back({d.points.size(), d.points.size() + 1});
    d.points.push_back(b.origin);
    d.points.push_back(b.origin + b.branch);
    state.values.push_back(0.0);
    step.values.push_back(0.0);
    radius.values.push_back(b.radius);
    fn.values.push_back(b.normal_force);
    push(shear, b.shear_force);
    push(twist, b.twisting_moment);
    push(bend, b.bending_moment);
    sigma.values.push_back(b.sigma_max);
    tau.values.push_back(b.tau_max);
  }
  d.cell_data = {state, step, radius, fn, shear, twist, bend, sigma, tau};
  return d;
}

PolyData contacts_polydata(const Simulation& sim) {
  PolyData d;
  DataArray id_a{"id_a", 1, true, {}}, id_b{"id_b", 1, true, {}}, wall{"wall", 1, true, {}},
      overlap{"overlap", 1, false, {}}, fn{"fn", 1, false, {}}, normal_force{"normal_force", 3, false, {}},
      shear{"shear_force", 3, false, {}}, force{"force", 3, false, {}}, bonded{"bonded", 1, true, {}},
      sliding{"sliding", 1, true, {}};
  const auto push = [](DataArray& a, const Vec3& v) { a.values.insert(a.values.end(), {v.x, v.y, v.z}); };
  for (const ContactForceRecord& c : contact_forces(sim)) {
    const bool at_wall = c.wall != ContactForceRecord::no_wall;
    d.lines.push_back({d.points.size(), d.points.size() + 1});
    d.points.push_back(c.origin);
    d.points.push_back(c.origin + c.branch);
    id_a.values.push_back(at_wall ? -1.0 : static_cast<double>(c.id_a));
    id_b.values.push_back(static_cast<double>(c.id_b));
    wall.values.push_back(at_wall ? static_cast<double>(c.wall) : -1.0);
    overlap.values.push_back(c.overlap);
    fn.values.push_back(c.normal_force);
    push(normal_force, c.normal_force_vector);
    push(shear, c.shear_force);
    push(force, c.force);
    bonded.values.push_back(c.bonded ? 1.0 : 0.0);
    sliding.values.push_back(c.sliding ? 1.0 : 0.0);
  }
  d.cell_data = {id_a, id_b, wall, overlap, fn, normal_force, shear, force, bonded, sliding};
  d.field_data = {wall_names(sim)};
  return d;
}

PolyData walls_polydata(const Simulation& sim, int segments) {
  PolyData d;
  DataArray index{"wall", 1, true, {}}, stress{"stress", 1, false, {}}, force{"force", 3, false, {}};
  const auto box = particle_box(sim);
  const Vec3 centre = 0.5 * (box[0] + box[1]), span = box[1] - box[0];
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    const Wall& wall = sim.walls[w];
    if (wall.is_plane()) {
      const auto t = wall.tangents();
      std::array<double, 2> half{};
      for (int k = 0; k < 2; ++k)
        half[static_cast<std::size_t>(k)] =
            wall.half_extent ? (*wall.half_extent)[static_cast<std::size_t>(k)]
                             : 0.5 * (std::abs(t[static_cast<std::size_t>(k)].x) * span.x +
                                      std::abs(t[static_cast<std::size_t>(k)].y) * span.y +
                                      std::abs(t[static_cast<std::size_t>(k)].z) * span.z);
      // Bounded planes are centred on their point; unbounded ones on the particles' box.
      const Vec3 o = wall.half_extent ? wall.point : centre - dot(centre - wall.point, wall.normal) * wall.normal;
      const std::uint64_t first = d.points.size();
      for (const auto& [a, b] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}})
        d.points.push_back(o + (a * half[0]) * t[0] + (b * half[1]) * t[1]);
      d.polys.push_back({first, first + 1, first + 2, first + 3});
      index.values.push_back(static_cast<double>(w));
      stress.values.push_back(sim.wall_stress(w));
      force.values.insert(force.values.end(), {wall.force.x, wall.force.y, wall.force.z});
    } else {
      const Vec3 axis = wall.normal;
      const Vec3 seed = std::abs(axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      const Vec3 u = (seed - dot(seed, axis) * axis) / norm(seed - dot(seed, axis) * axis);
      const Vec3 v = cross(axis, u);
      const double half = wall.half_extent ? (*wall.half_extent)[0]
                                           : 0.5 * (std::abs(axis.x) * span.x + std::abs(axis.y) * span.y +
                                                    std::abs(axis.z) * span.z);
      const Vec3 o = wall.half_extent ? wall.point : wall.point + dot(centre - wall.point, axis) * axis;
      const std::uint64_t first = d.points.size();
      for (int k = 0; k < segments; ++k) {
        const double phi = 2.0 * std::numbers::pi * k / segments;
        const Vec3 r = wall.radius * (std::cos(phi) * u + std::sin(phi) * v);
        d.points.push_back(o + r - half * axis);
        d.points.push_back(o + r + half * axis);
      }
      for (int k = 0; k < segments; ++k) {
        const std::uint64_t a = first + 2 * static_cast<std::uint64_t>(k);
        const std::uint64_t b = first + 2 * static_cast<std::uint64_t>((k + 1) % segments);
        d.polys.push_back({a, b, b + 1, a + 1});
        index.values.push_back(static_cast<double>(w));
        stress.values.push_back(sim.wall_stress(w));
        force.values.insert(force.values.end(), {wall.force.x, wall.force.y, wall.force.z});
      }
    }
  }
  d.cell_data = {index, stress, force};
  d.field_data = {wall_names(sim)};
  return d;
}

}  // namespace dembreak::vtk
