// Newmark integration of the 3-DOF ship (paper Eq. 27-34, MODEL.md §8) with
// lambda = 1/2, beta = 1/6 (linear acceleration within the step):
//   nu(k+1)  = nu(k) + 1/2 nu_dot(k) dt + 1/2 nu_dot(k+1) dt             (Eq. 29)
//   d_B      = nu(k) dt + 1/3 nu_dot(k) dt^2 + 1/6 nu_dot(k+1) dt^2     (Eq. 30)
// d_B is the displacement over the step in the body frame of step k.  Its
// translation is rotated into E with the mid-step heading psi(k) + d_psi/2
// (Decision, MODEL.md §8: rotating with psi(k) alone is first-order in the
// rotation and makes a steady turn drift; the midpoint is second-order).
#pragma once

#include "levelice/ice/geometry.hpp"

namespace levelice {

/// Kinematic state at one time: pose in E, velocity and acceleration in B.
struct KinematicState {
  Pose2 eta;                       ///< x, y (m), psi (rad)
  Vec3 nu = Vec3::Zero();          ///< u, v (m/s), r (rad/s)
  Vec3 nu_dot = Vec3::Zero();      ///< u', v' (m/s^2), r' (rad/s^2)
  Twist2 twist() const { return {nu(0), nu(1), nu(2)}; }
};

/// The state at k+1 implied by an acceleration nu_dot(k+1) = a1 (Eq. 29-30).
KinematicState newmark_advance(const KinematicState& k, const Vec3& a1, double dt);

}  // namespace levelice
