#pragma once
// Rigid planar wall (physics.md §4.1): a point, a unit normal pointing into the specimen and a
// prescribed velocity along that normal. Optionally bounded to a rectangle in its plane.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "contact/ContactStore.h"
#include "core/Vec3.h"

namespace dembreak {

struct WallContact {
  std::uint32_t slot = 0;
  ContactHistory history{};
  Vec3 force_on_ball{};
  Vec3 torque_on_ball{};
  double kn = 0.0;  ///< current normal stiffness (0 when open): the servo's K_w (§4.4)
};

class PlanarWall {
 public:
  std::string name;
  Vec3 point{};
  Vec3 normal{0, 0, 1};   ///< unit, into the specimen
  double velocity = 0.0;  ///< along `normal` (positive moves into the specimen) [m/s]
  double friction = 0.0;  ///< μ_w; contact uses min(μ_ball, μ_w); frictionless by default
  /// Rectangle half-extents along two in-plane axes; empty = infinite plane.
  std::optional<std::array<double, 2>> half_extent;
  /// Area for the wall stress; if empty and part of a box, the box computes it (§4.3).
  std::optional<double> area;

  // Contact candidates (slots within R + skin), rebuilt with the neighbour list.
  std::vector<WallContact> contacts;

  // Results of the last force evaluation.
  Vec3 force{};               ///< total force exerted on the wall by the balls
  double normal_force = 0.0;  ///< Σ F_n ≥ 0 (compression positive)
  double stiffness = 0.0;     ///< Σ K_n over touching contacts
  std::size_t touching = 0;
  double displacement_since_rebuild = 0.0;

  PlanarWall() = default;
  PlanarWall(std::string name_, Vec3 point_, Vec3 normal_);

  /// In-plane unit axes (u, w) with u × w = normal.
  std::array<Vec3, 2> tangents() const;
  /// Signed distance of x from the plane, positive on the specimen side.
  double distance(const Vec3& x) const { return dot(x - point, normal); }
  bool within_extent(const Vec3& x) const;
  void advance(double dt);
};

}  // namespace dembreak
