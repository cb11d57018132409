#pragma once
// VTK pieces of one model state: the particles with their fields and per-particle stress, the
// bonds (intact as lines with their forces and moments, failures as vertices at their contact
// points), the walls with their names and resultants, and the contacts as lines with their forces.
#include <cstdint>
#include <vector>

#include "engine/Simulation.h"
#include "measure/Measurement.h"
#include "vtk/VtkWriter.h"

namespace dembreak::vtk {

/// Love–Weber stress of each particle on the forces of the last cycle, compression positive:
/// σ_p = −(1/V_p) Σ_c sym((x_c − x_p) ⊗ f_{c→p}) over its touching or bonded contacts and its
/// wall contacts, with the contact point and force of src/measure (docs/model.md §7.1, §0.3); bond
/// moments are not included. Σ_p V_p σ_p over a region's set S is −Σ_p Σ_c (x_c − x_p) ⊗ f, the
/// sum that measure_region scales by (1 − n)/Σ V_p.
std::vector<StressTensor> particle_stresses(const Simulation& sim);

/// Points at the particle centres: id, radius, velocity, angular_velocity, stiffness_factor,
/// crushed (0/1 per slot; empty = none), contact_radius (what the contact laws see:
/// crushed_radius_factor), stress (9 components, Pa, compression positive).
PolyData particles_polydata(const Simulation& sim, const std::vector<std::uint8_t>& crushed);
/// Intact bonds as lines between the bonded centres (state 0); each logged failure as a vertex
/// at its contact point x_c (state 1 tension, 2 shear). Cell arrays: state; step (a failure's
/// cycle, counted as history.csv counts steps; 0 for a line); bond_radius R̄; fn F̄_n (compression
/// positive), shear_force F̄_s, twisting_moment M̄_t n, bending_moment M̄_b (zero for a failure);
/// sigma_max, tau_max (docs/model.md §2.4; at failure for a vertex). SI units.
PolyData bonds_polydata(const Simulation& sim);
/// Planes as quads (their half-extent, or the particles' bounding box along their tangents),
/// cylinders as `segments` quads about the axis (their half-length, or the bounding box along
/// the axis). Cell arrays: wall (the wall's index into the field array wall_name), stress
/// (docs/model.md §4.3, Pa, compression positive), force (on the wall, N).
PolyData walls_polydata(const Simulation& sim, int segments = 64);
/// Touching or bonded contacts (ContactForceRecord) as lines from A to B, a wall contact from its
/// contact point to the ball's centre: force chains. Cell arrays: id_a (−1 at a wall), id_b, wall
/// (index into wall_name, −1 between balls), overlap; fn F_n of the contact law, normal_force,
/// shear_force (of the law) and force (law plus bond, on B); bonded, sliding (0/1). SI units.
PolyData contacts_polydata(const Simulation& sim);

}  // namespace dembreak::vtk
