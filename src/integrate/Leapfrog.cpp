#include "integrate/Leapfrog.h"

#include <algorithm>

#include "core/Parallel.h"

namespace dembreak {

double leapfrog_step(ParticleStore& p, const IntegrationSettings& s, double dt, std::span<const Vec3> ref_position,
                     std::span<const double> ref_radius) {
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
  const double* r = p.radius.data();
  const bool track = ref_position.size() == n && ref_radius.size() == n;
  const Vec3* xr = ref_position.data();
  const double* rr = ref_radius.data();
  // max |x − x_ref| + max (R − R_ref) bounds max (|x − x_ref| + R − R_ref) and needs one sqrt.
  double max_move2 = 0.0, max_growth = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_move2, max_growth) if (n > parallel_min_items)
  for (std::size_t i = 0; i < n; ++i) {
    if (!has_flag(flags[i], ParticleFlag::fixed_velocity)) {
      // v(t+Δt/2) = v(t−Δt/2) + (F + F_d) Δt / m; ω likewise with M and I (§3.3).
      const double cv = im[i] * dt, cw = ii[i] * dt;
      const Vec3 fi = f[i], ti = t[i];
      Vec3& vi = v[i];
      Vec3& wi = w[i];
      vi.x += (fi.x + local_damping_force(fi.x, vi.x, alpha)) * cv;
      vi.y += (fi.y + local_damping_force(fi.y, vi.y, alpha)) * cv;
      vi.z += (fi.z + local_damping_force(fi.z, vi.z, alpha)) * cv;
      wi.x += (ti.x + local_damping_force(ti.x, wi.x, alpha)) * cw;
      wi.y += (ti.y + local_damping_force(ti.y, wi.y, alpha)) * cw;
      wi.z += (ti.z + local_damping_force(ti.z, wi.z, alpha)) * cw;
    }
    x[i] += v[i] * dt;
    if (track) {
      max_move2 = std::max(max_move2, norm2(x[i] - xr[i]));
      max_growth = std::max(max_growth, r[i] - rr[i]);
    }
  }
  return std::sqrt(max_move2) + max_growth;
}

}  // namespace dembreak
