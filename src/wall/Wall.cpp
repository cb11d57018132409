#include "wall/Wall.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/Error.h"

namespace dembreak {

Wall::Wall(std::string name_, Vec3 point_, Vec3 normal_) : name(std::move(name_)), point(point_) {
  const double len = norm(normal_);
  if (!(len > 0.0)) throw InputError("wall '" + name + "': normal must be a non-zero vector");
  normal = normal_ / len;
}

Wall Wall::cylinder(std::string name_, Vec3 axis_point, Vec3 axis, double radius_, bool inside_) {
  Wall w(std::move(name_), axis_point, axis);
  if (!(radius_ > 0.0)) throw InputError("wall '" + w.name + "': radius must be positive");
  w.shape = WallShape::cylinder;
  w.radius = radius_;
  w.inside = inside_;
  return w;
}

std::array<Vec3, 2> Wall::tangents() const {
  // Pick the global axis least aligned with the normal to build a stable in-plane basis.
  const Vec3 ax = std::abs(normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 u = cross(normal, cross(ax, normal));
  u = u / norm(u);
  return {u, cross(normal, u)};
}

bool Wall::within_extent(const Vec3& x) const {
  if (!half_extent) return true;
  const Vec3 r = x - point;
  if (shape == WallShape::cylinder) return std::abs(dot(r, normal)) <= (*half_extent)[0];
  const auto t = tangents();
  return std::abs(dot(r, t[0])) <= (*half_extent)[0] && std::abs(dot(r, t[1])) <= (*half_extent)[1];
}

void Wall::advance(double dt) {
  const double step = velocity * dt;
  if (shape == WallShape::plane)
    point += step * normal;
  else
    radius += inside ? -step : step;
  displacement_since_rebuild += std::abs(step);
}

double platen_separation(std::span<const Wall> walls, const Domain& domain) {
  double bottom = -std::numeric_limits<double>::infinity(), top = std::numeric_limits<double>::infinity();
  for (const auto& w : walls) {
    if (!w.is_plane()) continue;
    if (w.normal.z > 1.0 - 1e-12) bottom = std::max(bottom, w.point.z);
    if (w.normal.z < -1.0 + 1e-12) top = std::min(top, w.point.z);
  }
  if (std::isinf(bottom) || std::isinf(top)) return domain.hi.z - domain.lo.z;
  return top - bottom;
}

}  // namespace dembreak
