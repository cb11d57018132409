#pragma once
// Bond installation (docs/model.md §5.1 step 6): bond a seeded random fraction of the current
// ball–ball contacts, or every pair within a gap tolerance. A genesis step on the model, so it
// lives with the specimen, above the engine; the bond law and storage stay in src/bond/.
#include <cstddef>

#include "core/Distribution.h"
#include "core/Random.h"
#include "engine/Simulation.h"

namespace dembreak {

struct BondSettings {
  double fraction = 1.0;            ///< of the eligible contacts (U_n ≥ 0); used when gap_tolerance < 0
  double gap_tolerance = -1.0;      ///< ≥ 0: bond every pair with gap ≤ tolerance instead
  double cement_modulus = 0.0;      ///< Ē_c [Pa]; k̄_n = Ē_c/(R_A + R_B) (§2.2)
  double kn_over_ks = 5.0;          ///< κ̄ (pb_kn_over_ks)
  double moment_factor = 1.0;       ///< β
  double friction_angle_deg = 0.0;  ///< φ̄ of the Coulomb shear strength
  Distribution tensile_strength = Distribution::constant(0.0);
  Distribution cohesion = Distribution::constant(0.0);
  Distribution radius_multiplier{Distribution::Kind::uniform, 0.0, 1.0};
};

struct BondInstallReport {
  std::size_t eligible = 0;
  std::size_t installed = 0;
};

BondInstallReport install_bonds(Simulation& sim, const BondSettings& s, Random& rng);

}  // namespace dembreak
