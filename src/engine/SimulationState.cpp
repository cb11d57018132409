// Serialisation of a Simulation for checkpoints: every field the next cycle depends on, in the
// current slot order, so that a restored model continues bit-identically. Each type lists its
// members once (`members`); the same list writes and reads. Records are written member by
// member, never as raw structs, so the bytes never depend on padding and equal states give
// equal files.
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "crushing/CrushingParameters.h"
#include "engine/EngineParameters.h"
#include "engine/Simulation.h"
#include "io/BinaryStream.h"

namespace dembreak {

namespace {

template <class T, class U>
concept Is = std::is_same_v<std::remove_const_t<T>, U>;

template <class V, Is<ContactHistory> H>
void members(V& v, H& h) {
  v(h.shear_force), v(h.normal), v(h.state);
}
template <class V, Is<WallContact> C>
void members(V& v, C& c) {
  v(c.slot), v(c.history), v(c.force_on_ball), v(c.torque_on_ball), v(c.kn), v(c.fn), v(c.normal);
}
template <class V, Is<ParallelBond> B>
void members(V& v, B& b) {
  v(b.id_a), v(b.id_b), v(b.radius), v(b.radius_multiplier), v(b.kn), v(b.ks), v(b.tensile_strength), v(b.cohesion),
      v(b.tan_friction), v(b.stiffness_scale), v(b.fn), v(b.fs), v(b.mt), v(b.mb), v(b.normal), v(b.state);
}
template <class V, Is<BondBreak> E>
void members(V& v, E& e) {
  v(e.step), v(e.time), v(e.stage), v(e.mode), v(e.point), v(e.id_a), v(e.id_b), v(e.radius_multiplier),
      v(e.sigma_max), v(e.tau_max);
}
template <class V, Is<ServoControl> S>
void members(V& v, S& s) {
  v(s.active), v(s.target), v(s.ramp_start), v(s.ramp_end), v(s.ramp_cycles), v(s.ramp_done), v(s.relaxation),
      v(s.max_step_fraction), v(s.max_speed);
}
template <class V, Is<Domain> D>
void members(V& v, D& d) {
  v(d.lo), v(d.hi), v(d.periodic[0]), v(d.periodic[1]), v(d.periodic[2]), v(d.compression_rate), v(d.initial_length);
}
template <class V, Is<LinearContact> L>
void members(V& v, L& l) {
  v(l.convention), v(l.modulus), v(l.kn_over_ks), v(l.kn), v(l.ks), v(l.wall_length);
}
template <class V, Is<HertzMindlinContact> H>
void members(V& v, H& h) {
  v(h.shear_modulus), v(h.poisson_ratio), v(h.timestep_overlap);
}
template <class V, Is<ContactLaw> L>
void members(V& v, L& l) {
  v(l.linear);
  v.since(7, l.model), v.since(7, l.hertz);
}
template <class V, Is<IntegrationSettings> I>
void members(V& v, I& i) {
  v(i.local_damping), v(i.gravity), v(i.density_scale), v(i.safety_factor), v(i.fixed_timestep), v(i.timestep_interval);
}
template <class V, Is<NeighborSettings> N>
void members(V& v, N& n) {
  v(n.skin), v(n.sort_interval);
}
template <class V, Is<ParticleStore> P>
void members(V& v, P& p) {
  v(p.position), v(p.velocity), v(p.angular_velocity), v(p.force), v(p.torque), v(p.radius), v(p.density), v(p.mass),
      v(p.inertia), v(p.inv_mass), v(p.inv_inertia), v(p.friction), v(p.stiffness_factor), v(p.id), v(p.flags);
  v.since(3, p.crush_strength), v.since(3, p.crush_porosity), v.since(3, p.crush_factor);
  v.since(4, p.contact_radius_factor);
}
template <class V, Is<CrushingSettings> S>
void members(V& v, S& s) {
  v(s.enabled), v(s.distribution), v(s.mean_strength), v(s.weibull_modulus), v(s.strength_sd), v(s.strength_min),
      v(s.size_effect), v(s.reference_diameter), v(s.force), v(s.crushed_stiffness_factor), v(s.recovery),
      v(s.recovery_porosity_drop), v(s.recovery_porosity_initial), v(s.recovery_porosity_min),
      v(s.local_porosity_radius), v(s.lattice_spacing), v(s.check_interval), v(s.scales_bonds), v(s.breaks_bonds),
      v(s.seed);
  v.since(4, s.crushed_radius_factor);
}
template <class V, Is<CrushEvent> E>
void members(V& v, E& e) {
  v(e.step), v(e.time), v(e.stage), v(e.id), v(e.position), v(e.radius), v(e.sigma_ch), v(e.strength);
}
template <class V, Is<CrushingModel> C>
void members(V& v, C& c) {
  v(c.settings), v(c.events), v(c.strengths_assigned_below);
}
template <class V, Is<ContactStore> C>
void members(V& v, C& c) {
  v(c.a), v(c.b), v(c.shear_force), v(c.state), v(c.bond), v(c.force_on_b), v(c.owner_offset),
      v(c.incidence_offset), v(c.cross_slot), v(c.cross_force), v(c.cross_torque);
}
template <class V, Is<BondStore> B>
void members(V& v, B& b) {
  // Written bond by bond, as when the store was an array of ParallelBond: the bytes do not change.
  std::vector<ParallelBond> records = b.records();
  v(records);
  if constexpr (!std::is_const_v<B>) b.assign(records);
  v(b.breaks), v(b.moment_factor);
  v.since(3, b.failure_enabled);
}
template <class V, Is<Wall> W>
void members(V& v, W& w) {
  v(w.name), v(w.shape), v(w.point), v(w.normal), v(w.radius), v(w.inside), v(w.velocity), v(w.friction),
      v(w.half_extent), v(w.area), v(w.servo), v(w.contacts), v(w.force), v(w.normal_force), v(w.stiffness),
      v(w.touching), v(w.displacement_since_rebuild);
}

template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};
template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

struct Put;
struct Get;
template <class T>
concept Listed = requires(Put& p, const T& x) { members(p, x); };

/// Leaves: numbers, enums and Vec3 (three doubles, no padding); strings, optionals and vectors
/// (raw for plain leaves, element by element otherwise); listed records member by member.
struct Put {
  BinaryWriter& out;
  std::uint32_t format_version;
  void id_counter(const ParticleStore& p) { out.put(p.next_id()); }
  /// A field added in format `version`: written unless an older format is written.
  template <class T>
  void since(std::uint32_t version, const T& x) {
    if (version <= format_version) (*this)(x);
  }
  template <class T>
  void operator()(const T& x) {
    if constexpr (Listed<T>) {
      members(*this, x);
    } else if constexpr (std::is_same_v<T, std::string>) {
      out.put_string(x);
    } else if constexpr (is_optional<T>::value) {
      out.put<std::uint8_t>(x ? 1 : 0);
      if (x) (*this)(*x);
    } else if constexpr (is_vector<T>::value) {
      if constexpr (Listed<typename T::value_type> || !std::is_trivially_copyable_v<typename T::value_type>) {
        out.put<std::uint64_t>(x.size());
        for (const auto& e : x) (*this)(e);
      } else {
        out.put_vector(x);
      }
    } else {
      static_assert(std::has_unique_object_representations_v<T> || std::is_floating_point_v<T> ||
                    std::is_same_v<T, Vec3> || std::is_same_v<T, bool> ||
                    std::is_same_v<T, std::array<double, 2>>);
      out.put(x);
    }
  }
};

struct Get {
  BinaryReader& in;
  std::uint32_t format_version;
  void id_counter(ParticleStore& p) { p.set_next_id(in.get<std::uint64_t>()); }
  /// A field added in format `version`: read from files of that version on; older files leave
  /// the field as it is (its default, or the fill-in of load_state).
  template <class T>
  void since(std::uint32_t version, T& x) {
    if (format_version >= version) (*this)(x);
  }
  template <class T>
  void operator()(T& x) {
    if constexpr (Listed<T>) {
      members(*this, x);
    } else if constexpr (std::is_same_v<T, std::string>) {
      x = in.get_string();
    } else if constexpr (is_optional<T>::value) {
      if (in.get<std::uint8_t>()) {
        typename T::value_type v{};
        (*this)(v);
        x = v;
      } else {
        x.reset();
      }
    } else if constexpr (is_vector<T>::value) {
      if constexpr (Listed<typename T::value_type> || !std::is_trivially_copyable_v<typename T::value_type>) {
        const auto n = in.get<std::uint64_t>();
        if (n > in.remaining()) throw BinaryFormatError("record count past the end");
        x.assign(n, typename T::value_type{});
        for (auto& e : x) (*this)(e);
      } else {
        in.get_vector(x);
      }
    } else {
      in.get(x);
    }
  }
};

}  // namespace

/// The model's own list: public state, then the neighbour-list bookkeeping the next cycle uses.
template <class V, class S>
void simulation_members(V& v, S& s) {
  v(s.particles);
  v.id_counter(s.particles);
  v(s.contacts), v(s.bonds), v(s.walls), v(s.domain), v(s.contact_law), v(s.integration),
      v(s.neighbor), v(s.step), v(s.time), v(s.dt), v(s.counters.rebuilds), v(s.counters.sorts), v(s.stage_names),
      v(s.stage_index), v(s.rebuild_requested_), v(s.last_sort_step_), v(s.ref_position_), v(s.ref_radius_),
      v(s.affine_strain_since_rebuild_), v(s.max_move_since_rebuild_), v(s.skin_at_rebuild_), v(s.rmax_at_rebuild_),
      v(s.rmin_at_rebuild_);
  v.since(3, s.crushing);
}

void Simulation::save_state(BinaryWriter& out, std::uint32_t format_version) const {
  Put put{out, format_version};
  simulation_members(put, *this);
}

void Simulation::load_state(BinaryReader& in, std::uint32_t format_version) {
  *this = Simulation{};
  Get get{in, format_version};
  simulation_members(get, *this);
  // The settings as the scenario reads them: a value its description refuses (a hand-edited or
  // re-signed file) stops here instead of in the first cycle.
  for (const auto& outside : {value_outside_hard_range("[integration]", integration_parameters, integration),
                              value_outside_hard_range("[neighbor]", neighbor_parameters, neighbor),
                              value_outside_hard_range("[crushing]", crushing_parameters, crushing.settings)})
    if (outside) throw BinaryFormatError(*outside);
  pending_breaks_.clear();
  wall_stash_.clear();
  auto& p = particles;
  const std::size_t n = p.id.size();
  if (format_version < 3) {
    // Before grain crushing (format 2): no grain has crushed, strengths are drawn when crushing
    // is first enabled, and the stiffness factors stay as stored.
    p.crush_strength.assign(n, std::numeric_limits<double>::quiet_NaN());
    p.crush_porosity.assign(n, std::numeric_limits<double>::quiet_NaN());
    p.crush_factor.assign(n, 1.0);
    for (auto& f : p.flags) f &= static_cast<std::uint8_t>(~static_cast<std::uint8_t>(ParticleFlag::crushed));
  }
  // Before the crushed grains' contact radius (format 3): every factor is 1.
  if (format_version < 4) p.contact_radius_factor.assign(n, 1.0);
  // The file passed its checksum; these checks refuse a consistent file that is not a model.
  for (std::size_t s : {p.position.size(), p.velocity.size(), p.angular_velocity.size(), p.force.size(),
                        p.torque.size(), p.radius.size(), p.density.size(), p.mass.size(), p.inertia.size(),
                        p.inv_mass.size(), p.inv_inertia.size(), p.friction.size(), p.stiffness_factor.size(),
                        p.flags.size(), p.crush_strength.size(), p.crush_porosity.size(), p.crush_factor.size(),
                        p.contact_radius_factor.size()})
    if (s != n) throw BinaryFormatError("particle arrays of different lengths");
  const auto& c = contacts;
  const std::size_t nc = c.a.size();
  if (c.b.size() != nc || c.shear_force.size() != nc || c.state.size() != nc || c.bond.size() != nc ||
      c.force_on_b.size() != nc || c.cross_slot.size() != nc)
    throw BinaryFormatError("contact arrays of different lengths");
  for (std::size_t k = 0; k < nc; ++k) {
    if (c.a[k] >= n || c.b[k] >= n) throw BinaryFormatError("contact refers to a missing particle");
    if (c.bond[k] >= static_cast<std::int64_t>(bonds.size()))
      throw BinaryFormatError("contact refers to a missing bond");
  }
  // Until the next neighbour rebuild the force loop indexes with the stored layout; a model whose
  // next cycle rebuilds it first is not bound by it.
  if (!rebuild_requested_ && ref_position_.size() == n && !c.layout_consistent(n))
    throw BinaryFormatError("contact layout (owner offsets, cross-block slots) does not match the contacts");
  for (const auto& w : walls) {
    if (w.shape != WallShape::plane && w.shape != WallShape::cylinder) throw BinaryFormatError("unknown wall shape");
    for (const auto& wc : w.contacts)
      if (wc.slot >= n) throw BinaryFormatError("wall contact refers to a missing particle");
  }
  if (contact_law.model != ContactModel::linear && contact_law.model != ContactModel::hertz_mindlin)
    throw BinaryFormatError("unknown contact law");
  const auto convention = contact_law.linear.convention;
  if (convention != StiffnessConvention::pfc4 && convention != StiffnessConvention::pfc5 &&
      convention != StiffnessConvention::constant)
    throw BinaryFormatError("unknown stiffness convention");
  if (stage_index >= stage_names.size()) throw BinaryFormatError("stage index out of range");
  for (const auto& e : bonds.breaks)
    if (e.stage >= stage_names.size()) throw BinaryFormatError("bond failure of a missing stage");
  for (const auto& e : crushing.events)
    if (e.stage >= stage_names.size()) throw BinaryFormatError("crushing event of a missing stage");
}

}  // namespace dembreak
