#pragma once
// Balls placed one by one at given positions, with an initial velocity and spin (two-body tests,
// a specimen read from a file): the checks that they fit among the balls and walls already there,
// and their insertion into a model. A genesis step on the model, beside the random packing.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/Vec3.h"
#include "engine/Simulation.h"

namespace dembreak {

struct PlacedBall {
  Vec3 position{};
  double radius = 0.0;
  Vec3 velocity{};  ///< v(−Δt/2) of docs/model.md §3.6
  Vec3 spin{};
  double density = 0.0;
  double friction = 0.0;
  std::string origin;  ///< where the ball was given ("balls.3", "line 5 of 'balls.csv'"), for messages
};

/// Reads balls from a CSV file: a header naming the columns x,y,z,radius and optionally vx,vy,vz
/// and wx,wy,wz (each triple whole, any order), then one ball per row in SI units; blank lines
/// are skipped. Every ball gets `density` and `friction`. Throws InputError naming the file, the
/// line and the value.
std::vector<PlacedBall> read_placed_balls(const std::filesystem::path& file, double density, double friction);

/// Why the balls cannot be placed into `sim` as they are, naming the offending ball (its index in
/// `balls`, origin, position): the first whose centre lies outside the domain or behind a wall, or,
/// unless `allow_overlap`, that reaches into a wall or out of the domain on a non-periodic axis;
/// else the first, unless `allow_overlap`, that overlaps a ball of the model or an earlier ball of
/// the list. Balls that only touch fit (overlaps below 1e-9 of the radii are rounding). Empty
/// when every ball fits.
std::optional<std::string> placement_fault(const Simulation& sim, std::span<const PlacedBall> balls,
                                           bool allow_overlap);

/// Appends the balls (ids continue the model's), requests a neighbour rebuild and re-estimates
/// the time step (docs/model.md §3.4). The caller has checked placement_fault.
void place_balls(Simulation& sim, std::span<const PlacedBall> balls);

}  // namespace dembreak
