// The inertial number of docs/model.md §3.5, the quasi-static check every cycling stage reports.
#pragma once

namespace dembreak {

class Simulation;

/// The quasi-static limit of the inertial number (§3.5): a cycling stage above it is warned of.
inline constexpr double quasi_static_inertial_number = 1e-3;

/// ε̇ of the walls: the largest closing rate |v_a + v_b| / L of a pair of facing planes (each
/// velocity along its own inward normal, L their separation), |v| / R of a cylinder, and |v| over
/// the domain's extent for a plane that faces none. 0 when no wall moves.
double wall_strain_rate(const Simulation& sim);

/// I = ε̇ d̄ sqrt(ρ/p) (§3.5): ε̇ = wall_strain_rate, d̄ the mean diameter, ρ the inertial density
/// (density scaling included), p the mean stress on the walls that touch balls. 0 with no moving
/// wall or no wall stress.
double inertial_number(const Simulation& sim);

}  // namespace dembreak
