#pragma once

#include <Eigen/Core>
#include <optional>

namespace autochair::nav::doors {

// A wall's trace on the floor: the points p with normal . p = offset (2D, metres), the normal
// unit and pointing toward the viewpoint. Along-wall coordinates t run along direction(),
// which is to the right of someone at the viewpoint facing the wall, so a door's left edge has
// the smaller t.
struct WallLine {
  Eigen::Vector2f normal = Eigen::Vector2f::UnitX();
  float offset = 0.0f;  // m

  Eigen::Vector2f direction() const { return {-normal.y(), normal.x()}; }
  float Along(const Eigen::Vector2f& p) const { return direction().dot(p); }
  // Signed distance from the wall, positive on the viewpoint's side, m.
  float Across(const Eigen::Vector2f& p) const { return normal.dot(p) - offset; }
  Eigen::Vector2f PointAt(float t) const { return normal * offset + direction() * t; }
};

// The wall of plane a x + b y + c z + d = 0 at z = 0, facing `viewpoint`; nullopt when the
// plane is horizontal.
std::optional<WallLine> WallLineFromPlane(const Eigen::Vector4f& coefficients,
                                          const Eigen::Vector2f& viewpoint);

// Where two walls meet, or nullopt when the sine of their angle is below min_sine.
std::optional<Eigen::Vector2f> Intersect(const WallLine& a, const WallLine& b, float min_sine);

}  // namespace autochair::nav::doors
