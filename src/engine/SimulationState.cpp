// Serialisation of a Simulation for checkpoints: every field the next cycle depends on, in the
// current slot order, so that a restored model continues bit-identically.
#include "engine/Simulation.h"
#include "io/BinaryStream.h"

namespace dembreak {

namespace {

void put_particles(BinaryWriter& out, const ParticleStore& p) {
  out.put_vector(p.position);
  out.put_vector(p.velocity);
  out.put_vector(p.angular_velocity);
  out.put_vector(p.force);
  out.put_vector(p.torque);
  out.put_vector(p.radius);
  out.put_vector(p.density);
  out.put_vector(p.mass);
  out.put_vector(p.inertia);
  out.put_vector(p.inv_mass);
  out.put_vector(p.inv_inertia);
  out.put_vector(p.friction);
  out.put_vector(p.stiffness_factor);
  out.put_vector(p.id);
  out.put_vector(p.flags);
  out.put(p.next_id());
}

void get_particles(BinaryReader& in, ParticleStore& p) {
  in.get_vector(p.position);
  in.get_vector(p.velocity);
  in.get_vector(p.angular_velocity);
  in.get_vector(p.force);
  in.get_vector(p.torque);
  in.get_vector(p.radius);
  in.get_vector(p.density);
  in.get_vector(p.mass);
  in.get_vector(p.inertia);
  in.get_vector(p.inv_mass);
  in.get_vector(p.inv_inertia);
  in.get_vector(p.friction);
  in.get_vector(p.stiffness_factor);
  in.get_vector(p.id);
  in.get_vector(p.flags);
  p.set_next_id(in.get<std::uint64_t>());
  const std::size_t n = p.id.size();
  for (std::size_t s : {p.position.size(), p.velocity.size(), p.angular_velocity.size(), p.force.size(),
                        p.torque.size(), p.radius.size(), p.density.size(), p.mass.size(), p.inertia.size(),
                        p.inv_mass.size(), p.inv_inertia.size(), p.friction.size(), p.stiffness_factor.size(),
                        p.flags.size()})
    if (s != n) throw BinaryFormatError("particle arrays of different lengths");
}

void put_contacts(BinaryWriter& out, const ContactStore& c) {
  out.put_vector(c.a);
  out.put_vector(c.b);
  out.put_vector(c.history);
  out.put_vector(c.bond);
  out.put_vector(c.force_on_b);
  out.put_vector(c.torque_other);
  out.put_vector(c.owner_offset);
  out.put_vector(c.incidence_offset);
  out.put_vector(c.incidence);
}

void get_contacts(BinaryReader& in, ContactStore& c, std::size_t particles) {
  in.get_vector(c.a);
  in.get_vector(c.b);
  in.get_vector(c.history);
  in.get_vector(c.bond);
  in.get_vector(c.force_on_b);
  in.get_vector(c.torque_other);
  in.get_vector(c.owner_offset);
  in.get_vector(c.incidence_offset);
  in.get_vector(c.incidence);
  const std::size_t n = c.a.size();
  if (c.b.size() != n || c.history.size() != n || c.bond.size() != n || c.force_on_b.size() != n)
    throw BinaryFormatError("contact arrays of different lengths");
  for (std::size_t k = 0; k < n; ++k)
    if (c.a[k] >= particles || c.b[k] >= particles) throw BinaryFormatError("contact refers to a missing particle");
}

void put_wall(BinaryWriter& out, const Wall& w) {
  out.put_string(w.name);
  out.put(w.shape);
  out.put(w.point);
  out.put(w.normal);
  out.put(w.radius);
  out.put(w.inside);
  out.put(w.velocity);
  out.put(w.friction);
  out.put_optional(w.half_extent);
  out.put_optional(w.area);
  out.put(w.servo);
  out.put_vector(w.contacts);
  out.put(w.force);
  out.put(w.normal_force);
  out.put(w.stiffness);
  out.put(w.touching);
  out.put(w.displacement_since_rebuild);
}

Wall get_wall(BinaryReader& in, std::size_t particles) {
  Wall w;
  w.name = in.get_string();
  in.get(w.shape);
  if (w.shape != WallShape::plane && w.shape != WallShape::cylinder) throw BinaryFormatError("unknown wall shape");
  in.get(w.point);
  in.get(w.normal);
  in.get(w.radius);
  in.get(w.inside);
  in.get(w.velocity);
  in.get(w.friction);
  in.get_optional(w.half_extent);
  in.get_optional(w.area);
  in.get(w.servo);
  in.get_vector(w.contacts);
  for (const auto& c : w.contacts)
    if (c.slot >= particles) throw BinaryFormatError("wall contact refers to a missing particle");
  in.get(w.force);
  in.get(w.normal_force);
  in.get(w.stiffness);
  in.get(w.touching);
  in.get(w.displacement_since_rebuild);
  return w;
}

}  // namespace

void Simulation::save_state(BinaryWriter& out) const {
  put_particles(out, particles);
  put_contacts(out, contacts);
  out.put_vector(bonds.bonds);
  out.put_vector(bonds.breaks);
  out.put(bonds.moment_factor);
  out.put<std::uint64_t>(walls.size());
  for (const auto& w : walls) put_wall(out, w);
  out.put(domain);
  out.put(contact_law);
  out.put(integration);
  out.put(neighbor);
  out.put(step);
  out.put(time);
  out.put(dt);
  out.put(counters.rebuilds);
  out.put(counters.sorts);
  out.put<std::uint64_t>(stage_names.size());
  for (const auto& s : stage_names) out.put_string(s);
  out.put(stage_index);
  out.put(rebuild_requested_);
  out.put(last_sort_step_);
  out.put_vector(ref_position_);
  out.put_vector(ref_radius_);
  out.put(affine_strain_since_rebuild_);
  out.put(max_move_since_rebuild_);
  out.put(skin_at_rebuild_);
  out.put(rmax_at_rebuild_);
  out.put(rmin_at_rebuild_);
}

void Simulation::load_state(BinaryReader& in) {
  get_particles(in, particles);
  const std::size_t n = particles.size();
  get_contacts(in, contacts, n);
  in.get_vector(bonds.bonds);
  in.get_vector(bonds.breaks);
  in.get(bonds.moment_factor);
  for (const std::int32_t b : contacts.bond)
    if (b >= static_cast<std::int64_t>(bonds.bonds.size())) throw BinaryFormatError("contact refers to a missing bond");
  const auto wall_count = in.get<std::uint64_t>();
  if (wall_count > in.remaining()) throw BinaryFormatError("wall count past the end");
  walls.clear();
  for (std::uint64_t k = 0; k < wall_count; ++k) walls.push_back(get_wall(in, n));
  in.get(domain);
  in.get(contact_law);
  in.get(integration);
  in.get(neighbor);
  in.get(step);
  in.get(time);
  in.get(dt);
  counters = CycleCounters{};
  in.get(counters.rebuilds);
  in.get(counters.sorts);
  const auto stages = in.get<std::uint64_t>();
  if (stages > in.remaining()) throw BinaryFormatError("stage count past the end");
  stage_names.clear();
  for (std::uint64_t k = 0; k < stages; ++k) stage_names.push_back(in.get_string());
  in.get(stage_index);
  if (stage_index >= stage_names.size()) throw BinaryFormatError("stage index out of range");
  in.get(rebuild_requested_);
  in.get(last_sort_step_);
  in.get_vector(ref_position_);
  in.get_vector(ref_radius_);
  in.get(affine_strain_since_rebuild_);
  in.get(max_move_since_rebuild_);
  in.get(skin_at_rebuild_);
  in.get(rmax_at_rebuild_);
  in.get(rmin_at_rebuild_);
  pending_breaks_.clear();
  wall_stash_.clear();
}

}  // namespace dembreak
