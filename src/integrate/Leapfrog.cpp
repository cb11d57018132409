#include "integrate/Leapfrog.h"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "core/Parallel.h"

namespace dembreak {

namespace {

struct MotionArrays {
  Vec3* __restrict x;
  Vec3* __restrict v;
  Vec3* __restrict w;
  const Vec3* __restrict f;
  const Vec3* __restrict t;
  const double* __restrict im;
  const double* __restrict ii;
  const std::uint8_t* __restrict flags;
  const double* __restrict r;
  const Vec3* __restrict xr;
  const double* __restrict rr;
};

/// Order-preserving integer image of a double ≥ 0 (IEEE 754 bit pattern), and its inverse.
/// Integer max reductions vectorise; floating-point ones do not without -ffast-math. A negative
/// value maps to a negative integer, so max with 0 still clamps it to 0.
inline std::int64_t order_bits(double d) { return std::bit_cast<std::int64_t>(d); }
inline double from_order_bits(std::int64_t b) { return std::bit_cast<double>(b); }

/// v(t+Δt/2) = v(t−Δt/2) + (F + F_d) Δt / m for one component (§3.3).
inline double kick(double v, double f, double c, double alpha) { return v + (f + local_damping_force(f, v, alpha)) * c; }

/// Leapfrog step of slots [begin, end); raises max_move2 to max |x − x_ref|² and max_growth to
/// max (R − R_ref) over them (if tracked).
template <bool Track>
void advance_range(const MotionArrays& a, std::size_t begin, std::size_t end, double dt, double alpha, double& max_move2,
                   double& max_growth) {
  Vec3* __restrict x = a.x;
  Vec3* __restrict v = a.v;
  Vec3* __restrict w = a.w;
  const Vec3* __restrict f = a.f;
  const Vec3* __restrict t = a.t;
  const double* __restrict im = a.im;
  const double* __restrict ii = a.ii;
  const std::uint8_t* __restrict flags = a.flags;
  const double* __restrict r = a.r;
  const Vec3* __restrict xr = a.xr;
  const double* __restrict rr = a.rr;
  std::uint8_t any_fixed = 0;
  for (std::size_t i = begin; i < end; ++i) any_fixed |= flags[i];
  any_fixed &= static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
  if (any_fixed) {
    // Fixed-velocity balls keep their prescribed motion.
    for (std::size_t i = begin; i < end; ++i) {
      if (!has_flag(flags[i], ParticleFlag::fixed_velocity)) {
        const double cv = im[i] * dt, cw = ii[i] * dt;
        v[i] = {kick(v[i].x, f[i].x, cv, alpha), kick(v[i].y, f[i].y, cv, alpha), kick(v[i].z, f[i].z, cv, alpha)};
        w[i] = {kick(w[i].x, t[i].x, cw, alpha), kick(w[i].y, t[i].y, cw, alpha), kick(w[i].z, t[i].z, cw, alpha)};
      }
      x[i] += v[i] * dt;
      if constexpr (Track) {
        max_move2 = std::max(max_move2, norm2(x[i] - xr[i]));
        max_growth = std::max(max_growth, r[i] - rr[i]);
      }
    }
    return;
  }
  // The common case, no fixed balls: straight-line code on plain components (no struct
  // temporaries, no selects that would turn into masked accesses), which vectorises. Each lane
  // does the arithmetic of the loop above.
  std::int64_t move2 = 0, growth = 0;
#pragma GCC ivdep
  for (std::size_t i = begin; i < end; ++i) {
    const double cv = im[i] * dt, cw = ii[i] * dt;
    const double nvx = kick(v[i].x, f[i].x, cv, alpha), nvy = kick(v[i].y, f[i].y, cv, alpha),
                 nvz = kick(v[i].z, f[i].z, cv, alpha);
    const double nwx = kick(w[i].x, t[i].x, cw, alpha), nwy = kick(w[i].y, t[i].y, cw, alpha),
                 nwz = kick(w[i].z, t[i].z, cw, alpha);
    v[i].x = nvx;
    v[i].y = nvy;
    v[i].z = nvz;
    w[i].x = nwx;
    w[i].y = nwy;
    w[i].z = nwz;
    const double nx = x[i].x + nvx * dt, ny = x[i].y + nvy * dt, nz = x[i].z + nvz * dt;
    x[i].x = nx;
    x[i].y = ny;
    x[i].z = nz;
    if constexpr (Track) {
      const double dx = nx - xr[i].x, dy = ny - xr[i].y, dz = nz - xr[i].z;
      move2 = std::max(move2, order_bits(dx * dx + dy * dy + dz * dz));
      growth = std::max(growth, order_bits(r[i] - rr[i]));
    }
  }
  max_move2 = std::max(max_move2, from_order_bits(move2));
  max_growth = std::max(max_growth, from_order_bits(growth));
}

}  // namespace

double leapfrog_step(ParticleStore& p, const IntegrationSettings& s, double dt, std::span<const Vec3> ref_position,
                     std::span<const double> ref_radius) {
  const double alpha = s.local_damping;
  const std::size_t n = p.size();
  const bool track = ref_position.size() == n && ref_radius.size() == n;
  const MotionArrays a{p.position.data(), p.velocity.data(), p.angular_velocity.data(), p.force.data(),
                       p.torque.data(),   p.inv_mass.data(), p.inv_inertia.data(),      p.flags.data(),
                       p.radius.data(),   ref_position.data(), ref_radius.data()};
  // max |x − x_ref| + max (R − R_ref) bounds max (|x − x_ref| + R − R_ref) and needs one sqrt.
  constexpr std::size_t chunk = 2048;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  double max_move2 = 0.0, max_growth = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_move2, max_growth) if (n > parallel_min_items)
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t begin = c * chunk, end = std::min(n, begin + chunk);
    if (track)
      advance_range<true>(a, begin, end, dt, alpha, max_move2, max_growth);
    else
      advance_range<false>(a, begin, end, dt, alpha, max_move2, max_growth);
  }
  return std::sqrt(max_move2) + max_growth;
}

}  // namespace dembreak
