#pragma once
// Rigid walls (docs/model.md §4): an infinite or bounded plane (§4.1), or a cylinder about an axis
// with the specimen inside or outside (§4.2). Both move along their inward normal with a
// prescribed velocity or under servo stress control (§4.4).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "contact/ContactStore.h"
#include "core/Domain.h"
#include "core/Vec3.h"
#include "wall/Servo.h"

namespace dembreak {

struct WallContact {
  std::uint32_t slot = 0;
  ContactHistory history{};
  Vec3 force_on_ball{};
  Vec3 torque_on_ball{};
  double kn = 0.0;  ///< current normal stiffness (0 when open): the servo's K_w (§4.4)
  double fn = 0.0;  ///< current normal force ≥ 0
  Vec3 normal{};    ///< contact normal of the last evaluation (a cylinder's turns as the ball moves)
};

enum class WallShape : std::uint8_t { plane, cylinder };

class Wall {
 public:
  std::string name;
  WallShape shape = WallShape::plane;
  Vec3 point{};           ///< plane: a point on it; cylinder: a point on the axis
  Vec3 normal{0, 0, 1};   ///< plane: unit normal into the specimen; cylinder: unit axis direction
  double radius = 0.0;    ///< cylinder radius R_w
  bool inside = true;     ///< cylinder: the specimen is inside it (false: a core, balls outside)
  double velocity = 0.0;  ///< along the inward normal (positive moves into the specimen) [m/s]
  double friction = 0.0;  ///< μ_w; contact uses min(μ_ball, μ_w); frictionless by default
  /// Plane: rectangle half-extents along tangents(); cylinder: [half length along the axis, –].
  /// Empty = unbounded.
  std::optional<std::array<double, 2>> half_extent;
  /// Area for the wall stress; if empty it follows the current geometry (§4.3).
  std::optional<double> area;
  ServoControl servo;

  // Contact candidates (slots within R + skin), rebuilt with the neighbour list.
  std::vector<WallContact> contacts;

  // Results of the last force evaluation.
  Vec3 force{};               ///< total force exerted on the wall by the balls
  double normal_force = 0.0;  ///< Σ F_n ≥ 0 (compression positive)
  double stiffness = 0.0;     ///< Σ K_n over touching contacts
  std::size_t touching = 0;
  double displacement_since_rebuild = 0.0;

  Wall() = default;
  /// A plane through `point_` with inward normal `normal_` (normalised; zero is refused).
  Wall(std::string name_, Vec3 point_, Vec3 normal_);
  /// A cylinder of radius `radius_` about the axis through `axis_point` along `axis`.
  static Wall cylinder(std::string name_, Vec3 axis_point, Vec3 axis, double radius_, bool inside_ = true);

  bool is_plane() const { return shape == WallShape::plane; }
  /// In-plane unit axes (u, w) with u × w = normal.
  std::array<Vec3, 2> tangents() const;
  /// Signed gap from x to the wall surface, positive on the specimen side: U_n = R − distance.
  double distance(const Vec3& x) const {
    if (shape == WallShape::plane) return dot(x - point, normal);
    const double rho = norm(radial(x));
    return inside ? radius - rho : rho - radius;
  }
  /// Unit normal at the contact with a ball at x, from the wall into the ball (§4.1, §4.2).
  Vec3 contact_normal(const Vec3& x) const {
    if (shape == WallShape::plane) return normal;
    const Vec3 d = radial(x);
    const double rho = norm(d);
    const Vec3 e = rho > 0.0 ? d / rho : Vec3{1, 0, 0};
    return inside ? -e : e;
  }
  bool within_extent(const Vec3& x) const;
  void advance(double dt);

 private:
  /// Component of x − point normal to the cylinder axis.
  Vec3 radial(const Vec3& x) const {
    const Vec3 d = x - point;
    return d - dot(d, normal) * normal;
  }
};

/// Height of the vertical columns of docs/model.md §7.3: the current separation of the walls with
/// normals ±z (the platens, §4.3), or the domain's z-extent when there are none. Here, from the
/// walls and the cell alone, so that crushing (below the model) and measurement (on it) share it.
double platen_separation(std::span<const Wall> walls, const Domain& domain);

}  // namespace dembreak
