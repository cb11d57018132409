#pragma once
// Linear contact with incremental Coulomb friction (physics.md §1). One law object serves
// ball–ball and ball–wall contacts; it is a small value type with no I/O so that the force loop
// inlines it and tests can drive it alone.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/Vec3.h"

namespace dembreak {

/// How spring stiffnesses follow from the scenario's modulus (physics.md §1.2).
enum class StiffnessConvention {
  pfc4,      ///< per-ball springs k_n = 4 E_c R, combined in series (PFC 4 / P&C 2004)
  pfc5,      ///< K_n = π r_min² E* / (R_A + R_B) (PFC 5 deformability method)
  constant,  ///< K_n and K_s given directly (as PFC's and LAMMPS's Hooke models allow)
};

/// Length used for a ball–wall contact in the pfc5 convention (physics.md §1.2).
enum class WallLength { R, twoR };

struct ContactStiffness {
  double kn = 0.0;
  double ks = 0.0;
};

/// Parameters of the linear law. Friction is per ball (μ = min(μ_A, μ_B), PFC convention).
struct LinearContact {
  StiffnessConvention convention = StiffnessConvention::pfc4;
  double modulus = 0.0;     ///< E_c (pfc4) or E* (pfc5) [Pa]
  double kn_over_ks = 5.0;  ///< κ; default 5, see physics.md §2.6 for the Table 1 oddity
  double kn = 0.0;          ///< constant convention only [N/m]
  double ks = 0.0;          ///< constant convention only [N/m]
  WallLength wall_length = WallLength::R;

  /// Series factor for two stiffness multipliers: equals the series combination of two equal
  /// springs scaled by s_A and s_B, normalised so that s_A = s_B = s gives s.
  static double series_factor(double sa, double sb) {
    if (sa == sb) return sa;  // the common case (no crushing, no drilling): no division
    const double sum = sa + sb;
    return sum > 0.0 ? 2.0 * sa * sb / sum : 0.0;
  }

  ContactStiffness pair(double ra, double rb, double sa, double sb) const {
    double k = 0.0;
    switch (convention) {
      case StiffnessConvention::pfc4: {
        // k_n^(p) = 4 E_c R_p, series: K_n = kA kB / (kA + kB)            (physics.md §1.2 A)
        const double ka = 4.0 * modulus * ra * sa, kb = 4.0 * modulus * rb * sb;
        const double sum = ka + kb;
        k = sum > 0.0 ? ka * kb / sum : 0.0;
        break;
      }
      case StiffnessConvention::pfc5: {
        // K_n = π r_min² E* / (R_A + R_B)                                  (physics.md §1.2 B)
        const double r = std::min(ra, rb);
        k = std::numbers::pi * r * r * modulus / (ra + rb) * series_factor(sa, sb);
        break;
      }
      case StiffnessConvention::constant:
        return {kn * series_factor(sa, sb), ks * series_factor(sa, sb)};
    }
    return {k, k * (1.0 / kn_over_ks)};  // the reciprocal is loop-invariant in the force loop
  }

  ContactStiffness wall(double r, double s) const {
    double k = 0.0;
    switch (convention) {
      case StiffnessConvention::pfc4:
        // Wall mirrors the ball, k^w = k^(p): K_n = 2 E_c R                 (physics.md §1.2 A)
        k = 2.0 * modulus * r * s;
        break;
      case StiffnessConvention::pfc5: {
        // A = π R², L = R (facet adds no curvature) or 2R                   (physics.md §1.2 B)
        const double len = wall_length == WallLength::R ? r : 2.0 * r;
        k = std::numbers::pi * r * r * modulus / len * s;
        break;
      }
      case StiffnessConvention::constant:
        return {kn * s, ks * s};
    }
    return {k, k * (1.0 / kn_over_ks)};  // the reciprocal is loop-invariant in the force loop
  }
};

/// Rotates a stored shear vector (force, or later a bending moment) into the current contact
/// plane: rigid rotation of the normal, spin about the new normal, removal of the residual normal
/// part, magnitude restored (physics.md §1.1 step 1).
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

/// Shear update shared by ball–ball and ball–wall contacts (physics.md §1.1 steps 1–3).
/// `shear` is the stored F_s (force on B), updated in place; returns true if the contact slides.
inline bool update_shear_force(Vec3& shear, const Vec3& n_old, const Vec3& n, bool was_touching, const Vec3& spin_dt,
                               const Vec3& shear_displacement, double ks, double friction_limit) {
  if (was_touching) {
    shear = rotate_into_plane(shear, n_old, n, spin_dt);
  } else {
    shear = Vec3{};
  }
  shear -= ks * shear_displacement;
  const double fs2 = norm2(shear);
  if (fs2 > friction_limit * friction_limit) {
    shear *= (friction_limit > 0.0 ? friction_limit / std::sqrt(fs2) : 0.0);
    return true;
  }
  return false;
}

}  // namespace dembreak
