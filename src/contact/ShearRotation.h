#pragma once
// Turning a stored shear vector into the current contact plane (docs/model.md §1.1 step 1) and
// the Coulomb cap (step 3): shared by the contact laws (contact/ContactLaw.h) and the parallel
// bond (bond/ParallelBond.h, for F̄_s and M̄_b).
#include <cmath>

#include "core/Vec3.h"

namespace dembreak {

/// Rotates a stored shear vector (force, or a bond's bending moment) into the current contact
/// plane: rigid rotation of the normal, spin about the new normal, removal of the residual normal
/// part, magnitude restored (docs/model.md §1.1 step 1). The ball–wall variant.
inline Vec3 rotate_into_plane(const Vec3& v, const Vec3& n_old, const Vec3& n_new, const Vec3& spin_dt) {
  const double mag2 = norm2(v);
  if (mag2 == 0.0) return v;
  // (n_old × n_new) × v = n_new (n_old·v) − n_old (n_new·v) = −n_old (n_new·v), as v ⊥ n_old.
  Vec3 f = v - dot(n_new, v) * n_old;
  f += cross(spin_dt, f);
  f -= dot(f, n_new) * n_new;
  const double f2 = norm2(f);
  if (!(f2 > 0.0)) return f;
  // sqrt(mag2/f2) = sqrt(1 + e) = 1 + e/2 − e²/8 + … with e = (mag2 − f2)/f2; one step's rotation makes
  // |e| ~ (Δθ)² ≲ 1e-8, so the quadratic form is exact to rounding and saves a sqrt.
  const double e = (mag2 - f2) / f2;
  if (std::abs(e) < 1e-6) return f * (1.0 + e * (0.5 - 0.125 * e));
  return f * std::sqrt(mag2 / f2);
}

/// rotate_into_plane as straight-line code (selects for its early returns), the same arithmetic
/// (the compiler may contract its products into FMAs elsewhere, so the last bit can differ): the
/// parallel bond's variant (F̄_s and M̄_b), so that the bond pass of the force loop vectorises.
inline Vec3 rotate_into_plane_selected(const Vec3& v, const Vec3& n_old, const Vec3& n_new, const Vec3& spin_dt) {
  const double mag2 = norm2(v);
  Vec3 f = v - dot(n_new, v) * n_old;
  f += cross(spin_dt, f);
  f -= dot(f, n_new) * n_new;
  const double f2 = norm2(f);
  const double e = (mag2 - f2) / f2;
  const double series = 1.0 + e * (0.5 - 0.125 * e), root = std::sqrt(mag2 / f2);
  const double scale = std::abs(e) < 1e-6 ? series : root;
  // A zero v stays itself; an f without magnitude (f2 = 0, or NaN) is returned unscaled.
  return select(mag2 == 0.0, v, select(f2 > 0.0, f * scale, f));
}

/// Rotates the stored shear force of a ball–ball contact into the current contact plane
/// without the previous normal (docs/model.md §1.1 step 1, in the form of LAMMPS's
/// gran/hooke/history and granular styles): the part of F_s along the new normal n is removed,
/// F_s is turned about n by the mean spin, F ← F + (ω̄·n Δt) n × F, and its magnitude is restored.
/// `spin_n_dt` = ½ (ω_A + ω_B)·n Δt.
///
/// Projection and the first-order tilt rotation of rotate_into_plane differ only at second order
/// in the tilt angle α per step: projection scales the component along the tilt direction by
/// cos α, the tilt rotation by 1 + α²/2. After the magnitude is restored both skew the direction
/// by (α²/2) sinβ cosβ per step (β: angle between F_s and the tilt axis), in opposite senses, so
/// both are first-order accurate and exactly preserve |F_s| and F_s ⊥ n. As F_s ⊥ n_old, n_old is
/// not needed: 24 bytes less history per contact. Kept apart from the wall variant because the
/// two differ in the last bits (the regression files pin both).
///
/// Straight-line code (selects, no branches), so that the force loop vectorises.
inline Vec3 rotate_shear_into_plane(const Vec3& v, const Vec3& n, double spin_n_dt) {
  const double mag2 = norm2(v);
  Vec3 f = v - dot(v, n) * n;
  f += spin_n_dt * cross(n, f);  // n × f ⊥ n: no new normal part
  const double f2 = norm2(f);
  // f = 0 (no stored force, or one along n) stays 0.
  const double scale = f2 > 0.0 ? std::sqrt(mag2 / f2) : 1.0;
  return f * scale;
}

/// Coulomb limit |F_s| ≤ μ F_n (docs/model.md §1.1 step 3) as a scale factor: 1 if the contact
/// sticks, μF_n/|F_s| if it slides (0 if μF_n ≤ 0). Straight-line code for the force loop.
inline double coulomb_scale(double fs2, double friction_limit) {
  const double cap = friction_limit > 0.0 ? friction_limit / std::sqrt(fs2) : 0.0;
  return fs2 > friction_limit * friction_limit ? cap : 1.0;
}

}  // namespace dembreak
