#pragma once
// Parameters and spring stiffnesses of the linear contact (docs/model.md §1.2). The force and
// shear-history update of every law is in contact/ContactLaw.h.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/Vec3.h"

namespace dembreak {

/// How spring stiffnesses follow from the scenario's modulus (docs/model.md §1.2).
enum class StiffnessConvention {
  pfc4,      ///< per-ball springs k_n = 4 E_c R, combined in series (PFC 4 / P&C 2004)
  pfc5,      ///< K_n = π r_min² E* / (R_A + R_B) (PFC 5 deformability method)
  constant,  ///< K_n and K_s given directly (as PFC's and LAMMPS's Hooke models allow)
};

/// Length used for a ball–wall contact in the pfc5 convention (docs/model.md §1.2).
enum class WallLength { R, twoR };

struct ContactStiffness {
  double kn = 0.0;
  double ks = 0.0;
};

/// Parameters of the linear law. Friction is per ball (μ = min(μ_A, μ_B), PFC convention).
struct LinearContact {
  StiffnessConvention convention = StiffnessConvention::pfc4;
  double modulus = 0.0;     ///< E_c (pfc4) or E* (pfc5) [Pa]
  double kn_over_ks = 5.0;  ///< κ; default 5, see docs/model.md §2.6 for the Table 1 oddity
  double kn = 0.0;          ///< constant convention only [N/m]
  double ks = 0.0;          ///< constant convention only [N/m]
  WallLength wall_length = WallLength::R;

  /// Series factor for two stiffness multipliers: equals the series combination of two equal
  /// springs scaled by s_A and s_B, normalised so that s_A = s_B = s gives s.
  static double series_factor(double sa, double sb) {
    // sa = sb is the common case (no crushing, no drilling) and needs no division; written as
    // selects so that it vectorises.
    const double sum = sa + sb;
    return sa == sb ? sa : (sum > 0.0 ? 2.0 * sa * sb / sum : 0.0);
  }

  /// Pair stiffness for a convention known at compile time; straight-line code (selects, no
  /// branches) so that the force loop vectorises. pair() gives the same values bit for bit.
  template <StiffnessConvention C>
  ContactStiffness pair_as(double ra, double rb, double sa, double sb) const {
    if constexpr (C == StiffnessConvention::pfc4) {
      // k_n^(p) = 4 E_c R_p, series: K_n = kA kB / (kA + kB)            (docs/model.md §1.2 A)
      const double ka = 4.0 * modulus * ra * sa, kb = 4.0 * modulus * rb * sb;
      const double sum = ka + kb;
      const double k = sum > 0.0 ? ka * kb / sum : 0.0;
      return {k, k * (1.0 / kn_over_ks)};  // the reciprocal is loop-invariant in the force loop
    } else if constexpr (C == StiffnessConvention::pfc5) {
      // K_n = π r_min² E* / (R_A + R_B)                                  (docs/model.md §1.2 B)
      const double r = std::min(ra, rb);
      const double k = std::numbers::pi * r * r * modulus / (ra + rb) * series_factor(sa, sb);
      return {k, k * (1.0 / kn_over_ks)};
    } else {
      const double s = series_factor(sa, sb);
      return {kn * s, ks * s};
    }
  }

  ContactStiffness pair(double ra, double rb, double sa, double sb) const {
    switch (convention) {
      case StiffnessConvention::pfc4: return pair_as<StiffnessConvention::pfc4>(ra, rb, sa, sb);
      case StiffnessConvention::pfc5: return pair_as<StiffnessConvention::pfc5>(ra, rb, sa, sb);
      case StiffnessConvention::constant: break;
    }
    return pair_as<StiffnessConvention::constant>(ra, rb, sa, sb);
  }

  ContactStiffness wall(double r, double s) const {
    double k = 0.0;
    switch (convention) {
      case StiffnessConvention::pfc4:
        // Wall mirrors the ball, k^w = k^(p): K_n = 2 E_c R                 (docs/model.md §1.2 A)
        k = 2.0 * modulus * r * s;
        break;
      case StiffnessConvention::pfc5: {
        // A = π R², L = R (facet adds no curvature) or 2R                   (docs/model.md §1.2 B)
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

}  // namespace dembreak
