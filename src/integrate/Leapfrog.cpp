#include "integrate/Leapfrog.h"

namespace dembreak {

void leapfrog_step(ParticleStore& p, const IntegrationSettings& s, double dt) {
  const double alpha = s.local_damping;
  const std::size_t n = p.size();
  Vec3* x = p.position.data();
  Vec3* v = p.velocity.data();
  Vec3* w = p.angular_velocity.data();
  const Vec3* f = p.force.data();
  const Vec3* t = p.torque.data();
  const double* im = p.inv_mass.data();
  const double* ii = p.inv_inertia.data();
  const std::uint8_t* flags = p.flags.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (!has_flag(flags[i], ParticleFlag::fixed_velocity)) {
      // v(t+Δt/2) = v(t−Δt/2) + (F + F_d) Δt / m; ω likewise with M and I (§3.3).
      for (int k = 0; k < 3; ++k) {
        const double fk = f[i][k] + local_damping_force(f[i][k], v[i][k], alpha);
        v[i][k] += fk * im[i] * dt;
        const double tk = t[i][k] + local_damping_force(t[i][k], w[i][k], alpha);
        w[i][k] += tk * ii[i] * dt;
      }
    }
    x[i] += v[i] * dt;
  }
}

}  // namespace dembreak
