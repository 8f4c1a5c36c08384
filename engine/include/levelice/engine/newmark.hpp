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

#include <algorithm>
#include <cmath>
#include <utility>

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

/// The norm of Eq. 35: of (F1, F2, F6 / length), length the ship's Lpp.
inline double force_norm(const Vec3& tau, double length) {
  return std::sqrt(tau(0) * tau(0) + tau(1) * tau(1) + (tau(2) / length) * (tau(2) / length));
}

/// What the iteration of a step found.
struct ForceIteration {
  int iterations = 0;          ///< evaluations
  bool converged = false;      ///< Eq. 35 met within max_iterations
  double residual = 0;         ///< Eq. 35 at the last evaluation
  Vec3 force = Vec3::Zero();   ///< tau of the last evaluation
  bool stopped = false;        ///< left unconverged because stop(i) asked
};

/// The iteration of one Newmark step (paper Eq. 35; MODEL.md section 12,
/// decisions 13 and 25) as a fixed point tau = G(x) of the force x that the
/// trial state assumes (nu_dot(k+1) = M^-1 x).  `evaluate(x, i)` evaluates
/// the forces at that trial state (i = 0: x0, the predictor's force) and
/// returns them.  With r_i = G(x_i) - x_i, the step has converged when
/// |r_i| / max(|G(x_i)|, |x_i|, 1 N) < tolerance (the norm of force_norm):
/// the force a trial state produces agrees with the one it was computed
/// with.  Else x_{i+1} = x_i + w_i r_i, Aitken's dynamic relaxation (Irons &
/// Tuck 1969, as in partitioned fluid-structure coupling): w_0 = 1 and
///   w_i = -w_{i-1} (r_{i-1} . (r_i - r_{i-1})) / |r_i - r_{i-1}|^2,
/// kept in [0.01, 4].  While w = 1 the update is x_{i+1} = G(x_i) exactly,
/// the plain iteration, so a step that converges at its second evaluation
/// is the plain iteration's; a contraction close to 1 (slow) or below -1
/// (an oscillation that the plain iteration never leaves) converges in a
/// few evaluations.  A force that jumps between two trial states as a node
/// enters and leaves a contact has no fixed point; such a step is reported
/// as not converged.
///
/// `stop(i)`, asked after each evaluation i that has not converged, ends the
/// iteration there when it returns true (`stopped`; e.g. a trial whose only
/// use is the evaluation itself).  The overload without it never stops.
template <class Evaluate, class Stop>
ForceIteration iterate_force(const Vec3& x0, double length, double tolerance, int max_iterations,
                             Evaluate&& evaluate, Stop&& stop) {
  constexpr double kMinRelaxation = 0.01, kMaxRelaxation = 4.0;
  ForceIteration out;
  Vec3 x = x0, r_prev = Vec3::Zero();
  double w = 1.0;
  const double l2 = length * length;
  auto dot = [l2](const Vec3& p, const Vec3& q) { return p(0) * q(0) + p(1) * q(1) + p(2) * q(2) / l2; };
  for (int i = 0; i < max_iterations; ++i) {
    const Vec3 tau = evaluate(static_cast<const Vec3&>(x), i);
    ++out.iterations;
    out.force = tau;
    const Vec3 r = tau - x;
    const double scale = std::max({force_norm(tau, length), force_norm(x, length), 1.0});
    out.residual = force_norm(r, length) / scale;
    if (out.residual < tolerance) {
      out.converged = true;
      break;
    }
    if (stop(i)) {
      out.stopped = true;
      break;
    }
    if (i > 0) {
      const Vec3 dr = r - r_prev;
      const double dd = dot(dr, dr);
      if (dd > 0) w = std::clamp(-w * dot(r_prev, dr) / dd, kMinRelaxation, kMaxRelaxation);
    }
    r_prev = r;
    if (w == 1.0) x = tau;
    else x += w * r;
  }
  return out;
}

template <class Evaluate>
ForceIteration iterate_force(const Vec3& x0, double length, double tolerance, int max_iterations,
                             Evaluate&& evaluate) {
  return iterate_force(x0, length, tolerance, max_iterations, std::forward<Evaluate>(evaluate),
                       [](int) { return false; });
}

}  // namespace levelice
