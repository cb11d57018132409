#include "core/ParticleStore.h"

#include <limits>
#include <numbers>

namespace dembreak {

std::uint64_t ParticleStore::add(const ParticleInit& p, double density_scale) {
  const std::uint64_t new_id = next_id_++;
  position.push_back(p.position);
  velocity.push_back(p.velocity);
  angular_velocity.push_back(p.angular_velocity);
  force.push_back({});
  torque.push_back({});
  radius.push_back(p.radius);
  density.push_back(p.density);
  mass.push_back(0.0);
  inertia.push_back(0.0);
  inv_mass.push_back(0.0);
  inv_inertia.push_back(0.0);
  friction.push_back(p.friction);
  stiffness_factor.push_back(1.0);
  crush_strength.push_back(std::numeric_limits<double>::quiet_NaN());
  crush_porosity.push_back(std::numeric_limits<double>::quiet_NaN());
  crush_factor.push_back(1.0);
  contact_radius_factor.push_back(1.0);
  id.push_back(new_id);
  flags.push_back(p.flags);
  update_mass(size() - 1, density_scale);
  return new_id;
}

void ParticleStore::update_mass(std::size_t i, double density_scale) {
  const double r = radius[i];
  const double m = density[i] * density_scale * (4.0 / 3.0) * std::numbers::pi * r * r * r;
  mass[i] = m;
  inertia[i] = 0.4 * m * r * r;
  inv_mass[i] = m > 0.0 ? 1.0 / m : 0.0;
  inv_inertia[i] = inertia[i] > 0.0 ? 1.0 / inertia[i] : 0.0;
}

void ParticleStore::update_all_masses(double density_scale) {
  for (std::size_t i = 0; i < size(); ++i) update_mass(i, density_scale);
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}
template <class T>
void compact(std::vector<T>& v, std::span<const std::uint8_t> remove) {
  std::size_t w = 0;
  for (std::size_t r = 0; r < v.size(); ++r)
    if (!remove[r]) v[w++] = v[r];
  v.resize(w);
}
}  // namespace

void ParticleStore::permute(std::span<const std::uint32_t> order) {
  std::vector<Vec3> sv;
  std::vector<double> sd;
  std::vector<std::uint64_t> su;
  std::vector<std::uint8_t> sf;
  for (auto* v : {&position, &velocity, &angular_velocity, &force, &torque}) apply_order(*v, order, sv);
  for (auto* v : {&radius, &density, &mass, &inertia, &inv_mass, &inv_inertia, &friction, &stiffness_factor,
                  &crush_strength, &crush_porosity, &crush_factor, &contact_radius_factor})
    apply_order(*v, order, sd);
  apply_order(id, order, su);
  apply_order(flags, order, sf);
}

void ParticleStore::remove_if(std::span<const std::uint8_t> remove) {
  for (auto* v : {&position, &velocity, &angular_velocity, &force, &torque}) compact(*v, remove);
  for (auto* v : {&radius, &density, &mass, &inertia, &inv_mass, &inv_inertia, &friction, &stiffness_factor,
                  &crush_strength, &crush_porosity, &crush_factor, &contact_radius_factor})
    compact(*v, remove);
  compact(id, remove);
  compact(flags, remove);
}

}  // namespace dembreak
