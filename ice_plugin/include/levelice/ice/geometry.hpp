// Plane geometry shared by the ice module and the engine (MODEL.md §1).
//
// Earth frame E: x, y horizontal, z up; the ice sheet at z = 0.
// Body frame B: origin at the ship's centre of gravity on the waterline,
// x forward, y to port.  Heading psi: angle from E's x axis to B's x axis,
// counter-clockwise seen from above.  Names carry the frame: p_E, v_B.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace levelice {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;  ///< 3-DOF quantities (surge, sway, yaw)

/// z component of the 2-D cross product a x b.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
/// a rotated by +90 degrees.
inline Vec2 perp(const Vec2& a) { return {-a.y(), a.x()}; }

/// Ship pose in E: position of B's origin (m) and heading (rad).
struct Pose2 {
  double x = 0, y = 0, psi = 0;
  Vec2 position() const { return {x, y}; }
  /// body-frame point to earth frame
  Vec2 to_earth(const Vec2& p_B) const {
    const double c = std::cos(psi), s = std::sin(psi);
    return {x + c * p_B.x() - s * p_B.y(), y + s * p_B.x() + c * p_B.y()};
  }
  /// earth-frame point to body frame
  Vec2 to_body(const Vec2& p_E) const {
    const double c = std::cos(psi), s = std::sin(psi);
    const double dx = p_E.x() - x, dy = p_E.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  Vec2 rotate_to_earth(const Vec2& v_B) const {
    const double c = std::cos(psi), s = std::sin(psi);
    return {c * v_B.x() - s * v_B.y(), s * v_B.x() + c * v_B.y()};
  }
  Vec2 rotate_to_body(const Vec2& v_E) const {
    const double c = std::cos(psi), s = std::sin(psi);
    return {c * v_E.x() + s * v_E.y(), -s * v_E.x() + c * v_E.y()};
  }
};

/// A pose with the cosine and sine of its heading computed once, for loops
/// that transform many points.  The arithmetic is Pose2's, term for term, so
/// the results are the same to the last bit.
struct PoseFrame {
  double x = 0, y = 0, c = 1, s = 0;
  PoseFrame() = default;
  explicit PoseFrame(const Pose2& p) : x(p.x), y(p.y), c(std::cos(p.psi)), s(std::sin(p.psi)) {}
  Vec2 to_earth(const Vec2& p_B) const {
    return {x + c * p_B.x() - s * p_B.y(), y + s * p_B.x() + c * p_B.y()};
  }
  Vec2 to_body(const Vec2& p_E) const {
    const double dx = p_E.x() - x, dy = p_E.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  Vec2 rotate_to_body(const Vec2& v_E) const { return {c * v_E.x() + s * v_E.y(), -s * v_E.x() + c * v_E.y()}; }
  Vec2 rotate_to_earth(const Vec2& v_B) const { return {c * v_B.x() - s * v_B.y(), s * v_B.x() + c * v_B.y()}; }
};

/// Ship velocity in B: surge u (m/s), sway v (m/s), yaw rate r (rad/s).
struct Twist2 {
  double u = 0, v = 0, r = 0;
  /// velocity (in B) of the body point p_B
  Vec2 point_velocity(const Vec2& p_B) const { return {u - r * p_B.y(), v + r * p_B.x()}; }
};

/// Axis-aligned box in the plane.
struct Box2 {
  Vec2 lo{+1e300, +1e300}, hi{-1e300, -1e300};
  void expand(const Vec2& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  void inflate(double m) { lo.array() -= m; hi.array() += m; }
  bool overlaps(const Box2& b) const {
    return lo.x() <= b.hi.x() && b.lo.x() <= hi.x() && lo.y() <= b.hi.y() && b.lo.y() <= hi.y();
  }
};

}  // namespace levelice
