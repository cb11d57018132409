// Serialisation of a Simulation for checkpoints: every field the next cycle depends on, in the
// current slot order, so that a restored model continues bit-identically.
#include "engine/Simulation.h"
#include "io/BinaryStream.h"

#include <type_traits>

namespace dembreak {

namespace {

// Structs with padding are written member by member, so that the bytes never depend on
// uninitialised padding and equal states give equal files.
template <class V, class H>
void members(V& v, H& h) requires std::is_same_v<std::remove_const_t<H>, ContactHistory> {
  v(h.shear_force), v(h.normal), v(h.state);
}
template <class V, class C>
void members(V& v, C& c) requires std::is_same_v<std::remove_const_t<C>, WallContact> {
  v(c.slot), members(v, c.history), v(c.force_on_ball), v(c.torque_on_ball), v(c.kn), v(c.fn), v(c.normal);
}
template <class V, class B>
void members(V& v, B& b) requires std::is_same_v<std::remove_const_t<B>, ParallelBond> {
  v(b.id_a), v(b.id_b), v(b.radius), v(b.radius_multiplier), v(b.kn), v(b.ks), v(b.tensile_strength), v(b.cohesion),
      v(b.tan_friction), v(b.stiffness_scale), v(b.fn), v(b.fs), v(b.mt), v(b.mb), v(b.normal), v(b.state);
}
template <class V, class E>
void members(V& v, E& e) requires std::is_same_v<std::remove_const_t<E>, BondBreak> {
  v(e.step), v(e.time), v(e.stage), v(e.mode), v(e.point), v(e.id_a), v(e.id_b), v(e.radius_multiplier),
      v(e.sigma_max), v(e.tau_max);
}
template <class V, class S>
void members(V& v, S& s) requires std::is_same_v<std::remove_const_t<S>, ServoControl> {
  v(s.active), v(s.target), v(s.ramp_start), v(s.ramp_end), v(s.ramp_cycles), v(s.ramp_done), v(s.relaxation),
      v(s.max_step_fraction), v(s.max_speed);
}
template <class V, class D>
void members(V& v, D& d) requires std::is_same_v<std::remove_const_t<D>, Domain> {
  v(d.lo), v(d.hi), v(d.periodic[0]), v(d.periodic[1]), v(d.periodic[2]), v(d.compression_rate), v(d.initial_length);
}
template <class V, class L>
void members(V& v, L& l) requires std::is_same_v<std::remove_const_t<L>, LinearContact> {
  v(l.convention), v(l.modulus), v(l.kn_over_ks), v(l.kn), v(l.ks), v(l.wall_length);
}
template <class V, class I>
void members(V& v, I& i) requires std::is_same_v<std::remove_const_t<I>, IntegrationSettings> {
  v(i.local_damping), v(i.gravity), v(i.density_scale), v(i.safety_factor), v(i.fixed_timestep), v(i.timestep_interval);
}

struct Put {
  BinaryWriter& out;
  template <class T>
  void operator()(const T& x) {
    static_assert(std::has_unique_object_representations_v<T> || std::is_floating_point_v<T> ||
                  std::is_same_v<T, Vec3> || std::is_same_v<T, bool>);
    out.put(x);
  }
};
struct Get {
  BinaryReader& in;
  template <class T>
  void operator()(T& x) {
    in.get(x);
  }
};

template <class T>
void put_struct(BinaryWriter& out, const T& x) {
  Put p{out};
  members(p, x);
}
template <class T>
void get_struct(BinaryReader& in, T& x) {
  Get g{in};
  members(g, x);
}
template <class T>
void put_structs(BinaryWriter& out, const std::vector<T>& v) {
  out.put<std::uint64_t>(v.size());
  for (const T& x : v) put_struct(out, x);
}
template <class T>
void get_structs(BinaryReader& in, std::vector<T>& v) {
  const auto n = in.get<std::uint64_t>();
  if (n > in.remaining()) throw BinaryFormatError("record count past the end");
  v.assign(n, T{});
  for (T& x : v) get_struct(in, x);
}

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
  put_structs(out, c.history);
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
  get_structs(in, c.history);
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
  put_struct(out, w.servo);
  put_structs(out, w.contacts);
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
  get_struct(in, w.servo);
  get_structs(in, w.contacts);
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
  put_structs(out, bonds.bonds);
  put_structs(out, bonds.breaks);
  out.put(bonds.moment_factor);
  out.put<std::uint64_t>(walls.size());
  for (const auto& w : walls) put_wall(out, w);
  put_struct(out, domain);
  put_struct(out, contact_law);
  put_struct(out, integration);
  out.put(neighbor.skin);
  out.put(neighbor.sort_interval);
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
  get_structs(in, bonds.bonds);
  get_structs(in, bonds.breaks);
  in.get(bonds.moment_factor);
  for (const std::int32_t b : contacts.bond)
    if (b >= static_cast<std::int64_t>(bonds.bonds.size())) throw BinaryFormatError("contact refers to a missing bond");
  const auto wall_count = in.get<std::uint64_t>();
  if (wall_count > in.remaining()) throw BinaryFormatError("wall count past the end");
  walls.clear();
  for (std::uint64_t k = 0; k < wall_count; ++k) walls.push_back(get_wall(in, n));
  get_struct(in, domain);
  get_struct(in, contact_law);
  get_struct(in, integration);
  in.get(neighbor.skin);
  in.get(neighbor.sort_interval);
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
