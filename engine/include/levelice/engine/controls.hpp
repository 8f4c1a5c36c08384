// Control inputs as functions of time and state (MODEL.md §10.4).
#pragma once

#include "levelice/engine/newmark.hpp"
#include "levelice/engine/scenario.hpp"

namespace levelice {

struct ControlState {
  double propulsion = 1.0;   ///< power fraction k
  double rudder = 0.0;       ///< rudder angle, rad (+ to port), within the limit
};

/// Propulsion and rudder angle at time t: constant, a rudder step at
/// rudder_step_time, and before it (if enabled) the heading autopilot
/// delta = clamp(-kp wrap(psi - psi_ref) - kd r, +-max_rudder).
ControlState controls_at(const ControlSpec& spec, double max_rudder, double t,
                         const KinematicState& s);

}  // namespace levelice
