#include "wall/PlanarWall.h"

#include <cmath>

#include "core/Error.h"

namespace dembreak {

PlanarWall::PlanarWall(std::string name_, Vec3 point_, Vec3 normal_) : name(std::move(name_)), point(point_) {
  const double len = norm(normal_);
  if (!(len > 0.0)) throw InputError("wall '" + name + "': normal must be a non-zero vector");
  normal = normal_ / len;
}

std::array<Vec3, 2> PlanarWall::tangents() const {
  // Pick the global axis least aligned with the normal to build a stable in-plane basis.
  const Vec3 ax = std::abs(normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 u = cross(normal, cross(ax, normal));
  u = u / norm(u);
  return {u, cross(normal, u)};
}

bool PlanarWall::within_extent(const Vec3& x) const {
  if (!half_extent) return true;
  const auto t = tangents();
  const Vec3 r = x - point;
  return std::abs(dot(r, t[0])) <= (*half_extent)[0] && std::abs(dot(r, t[1])) <= (*half_extent)[1];
}

void PlanarWall::advance(double dt) {
  point += (velocity * dt) * normal;
  displacement_since_rebuild += std::abs(velocity * dt);
}

}  // namespace dembreak
