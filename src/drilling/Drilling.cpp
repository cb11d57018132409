#include "drilling/Drilling.h"

namespace dembreak {

std::vector<std::uint8_t> grains_in_hole(const ParticleStore& particles, const VerticalAxis& axis, double radius) {
  std::vector<std::uint8_t> in(particles.size(), 0);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Vec3& x = particles.position[i];
    in[i] = (x.x - axis.x) * (x.x - axis.x) + (x.y - axis.y) * (x.y - axis.y) < radius * radius ? 1 : 0;
  }
  return in;
}

void scale_grain_stiffness(ParticleStore& particles, ContactStore& contacts, BondStore& bonds, const Domain& domain,
                           const ContactLaw& law, std::span<const std::uint8_t> grains, double ratio) {
  auto& p = particles;
  const auto in = grains;
  // The ball factors of the inside balls scale by `ratio`; the stored shear force of each
  // affected contact scales with the law's shear stiffness, K_s(new)/K_s(old), at its overlap.
  std::vector<double> sf_old = p.stiffness_factor;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (in[i]) p.stiffness_factor[i] *= ratio;
  auto& cs = contacts;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const std::uint32_t i = cs.a[k], j = cs.b[k];
    if (!in[i] && !in[j]) continue;
    Vec3 d = p.position[j] - p.position[i];
    domain.minimum_image(d);
    const double overlap = p.radius[i] + p.radius[j] - norm(d);
    const double before = pair_response(law, p.radius[i], p.radius[j], sf_old[i], sf_old[j], overlap).ks;
    const double after =
        pair_response(law, p.radius[i], p.radius[j], p.stiffness_factor[i], p.stiffness_factor[j], overlap).ks;
    cs.shear_force[k] *= before > 0.0 ? after / before : 0.0;
    if (cs.bond[k] >= 0) {
      const auto b = static_cast<std::size_t>(cs.bond[k]);
      bonds.stiffness_scale[b] *= ratio;
      bonds.fn[b] *= ratio;
      bonds.fs[b] *= ratio;
      bonds.mt[b] *= ratio;
      bonds.mb[b] *= ratio;
    }
  }
}

void release_grain_bonds(ContactStore& contacts, BondStore& bonds, std::span<const std::uint8_t> grains) {
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    if (contacts.bond[c] < 0 || !(grains[contacts.a[c]] || grains[contacts.b[c]])) continue;
    bonds.state[static_cast<std::size_t>(contacts.bond[c])] = BondState::removed;
    contacts.bond[c] = -1;
  }
}

void delete_grains(ParticleStore& particles, BondStore& bonds, std::span<const std::uint8_t> grains) {
  if (!bonds.empty()) {
    std::vector<std::uint8_t> gone(particles.next_id(), 0);
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (grains[i]) gone[particles.id[i]] = 1;
    for (std::size_t k = 0; k < bonds.size(); ++k)
      if (bonds.state[k] == BondState::intact && (gone[bonds.id_a[k]] || gone[bonds.id_b[k]]))
        bonds.state[k] = BondState::removed;
  }
  particles.remove_if(grains);
}

}  // namespace dembreak
