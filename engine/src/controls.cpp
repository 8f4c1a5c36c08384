#include "levelice/engine/controls.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace levelice {

ControlState controls_at(const ControlSpec& spec, double max_rudder, double t,
                         const KinematicState& s) {
  ControlState c;
  c.propulsion = spec.propulsion;
  const bool stepped = spec.rudder_step_time >= 0 && t >= spec.rudder_step_time;
  if (stepped) {
    c.rudder = spec.rudder_step_angle;
  } else if (spec.autopilot) {
    const double err = std::remainder(s.eta.psi - spec.autopilot_heading, 2 * std::numbers::pi);
    c.rudder = -spec.autopilot_kp * err - spec.autopilot_kd * s.nu(2);
  } else {
    c.rudder = spec.rudder;
  }
  c.rudder = std::clamp(c.rudder, -max_rudder, max_rudder);
  return c;
}

}  // namespace levelice
