#include "measure/ContactForces.h"

#include "engine/Simulation.h"

namespace dembreak {

namespace {

/// Contact radius of a slot: what the contact laws see (crushed_radius_factor, docs/model.md §6.5).
double contact_radius(const ParticleStore& p, std::size_t i) { return p.radius[i] * p.contact_radius_factor[i]; }

}  // namespace

std::vector<ContactForceRecord> contact_forces(const Simulation& sim) {
  const ParticleStore& p = sim.particles;
  const ContactStore& cs = sim.contacts;
  const BondStore& bonds = sim.bonds;
  std::vector<ContactForceRecord> out;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    const bool touching = (cs.state[c] & bits(ContactState::touching)) != 0;
    const bool bonded = cs.bond[c] >= 0;
    if (!touching && !bonded) continue;
    const std::uint32_t a = cs.a[c], b = cs.b[c];
    ContactForceRecord r;
    r.id_a = p.id[a];
    r.id_b = p.id[b];
    Vec3 d = p.position[b] - p.position[a];
    sim.domain.minimum_image(d);
    const double dist = norm(d);
    const double ra = contact_radius(p, a);
    r.origin = p.position[a];
    r.branch = d;
    r.normal = d / dist;
    r.overlap = ra + contact_radius(p, b) - dist;
    r.point = p.position[a] + (ra - 0.5 * r.overlap) * r.normal;  // x_c of §0.3
    r.force = cs.force_on_b[c];
    r.bonded = bonded;
    r.sliding = (cs.state[c] & bits(ContactState::sliding)) != 0;
    if (touching) {
      // force_on_b holds F_n n + F_s of the law plus the bond's F̄_n n + F̄_s (§2.3); the stored
      // shear force is the law's F_s of the same cycle.
      Vec3 law = r.force;
      if (bonded) {
        const auto k = static_cast<std::size_t>(cs.bond[c]);
        law -= bonds.fn[k] * bonds.normal[k] + bonds.fs[k];
      }
      r.shear_force = cs.shear_force[c];
      r.normal_force_vector = law - r.shear_force;
      r.normal_force = norm(r.normal_force_vector);
    }
    out.push_back(r);
  }
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    const Wall& wall = sim.walls[w];
    for (const WallContact& wc : wall.contacts) {
      if (!(wc.kn > 0.0)) continue;  // touching, as Wall::touching counts them
      const std::uint32_t i = wc.slot;
      const double r_i = contact_radius(p, i);
      ContactForceRecord r;
      r.id_b = p.id[i];
      r.wall = w;
      r.normal = wall.contact_normal(p.position[i]);
      r.overlap = r_i - wall.distance(p.position[i]);
      r.point = p.position[i] - (r_i - 0.5 * r.overlap) * r.normal;  // the wall plays A (§0.3)
      r.origin = r.point;
      r.branch = p.position[i] - r.point;
      r.normal_force = wc.fn;
      r.normal_force_vector = wc.fn * wc.normal;
      r.shear_force = wc.history.shear_force;
      r.force = wc.force_on_ball;
      r.sliding = (wc.history.state & bits(ContactState::sliding)) != 0;
      out.push_back(r);
    }
  }
  return out;
}

std::vector<BondForceRecord> bond_forces(const Simulation& sim) {
  const ParticleStore& p = sim.particles;
  const std::vector<std::uint32_t> slot = sim.slot_of_id();
  const auto slot_of = [&](std::uint64_t id) {
    return id < slot.size() ? slot[id] : std::numeric_limits<std::uint32_t>::max();
  };
  std::vector<BondForceRecord> out;
  out.reserve(sim.bonds.size());
  for (const ParallelBond& b : sim.bonds.records()) {
    BondForceRecord r;
    r.id_a = b.id_a;
    r.id_b = b.id_b;
    r.state = b.state;
    r.radius = b.radius;
    r.normal = b.normal;
    r.tensile_strength = b.tensile_strength;
    const std::uint32_t i = slot_of(b.id_a), j = slot_of(b.id_b);
    if (i != std::numeric_limits<std::uint32_t>::max() && j != std::numeric_limits<std::uint32_t>::max()) {
      Vec3 d = p.position[j] - p.position[i];
      sim.domain.minimum_image(d);
      const double dist = norm(d);
      const double ri = contact_radius(p, i);
      const double overlap = ri + contact_radius(p, j) - dist;
      r.located = true;
      r.origin = p.position[i];
      r.branch = d;
      r.point = p.position[i] + (ri - 0.5 * overlap) * (d / dist);
    }
    if (b.state == BondState::intact) {
      r.normal_force = b.fn;
      r.shear_force = b.fs;
      r.twisting = b.mt;
      r.twisting_moment = b.mt * b.normal;
      r.bending_moment = b.mb;
      const BondStresses s = bond_stresses(b, sim.bonds.moment_factor);
      r.sigma_max = s.sigma_max;
      r.tau_max = s.tau_max;
      r.shear_strength = bond_shear_strength(b, s.sigma_normal);
    } else {
      r.shear_strength = bond_shear_strength(b, 0.0);
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace dembreak
