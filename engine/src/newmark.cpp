#include "levelice/engine/newmark.hpp"

#include <cmath>

namespace levelice {

KinematicState newmark_advance(const KinematicState& k, const Vec3& a1, double dt) {
  KinematicState n;
  n.nu = k.nu + 0.5 * dt * (k.nu_dot + a1);
  n.nu_dot = a1;
  const Vec3 d = k.nu * dt + (dt * dt / 3.0) * k.nu_dot + (dt * dt / 6.0) * a1;
  const double psi_mid = k.eta.psi + 0.5 * d(2);
  const double c = std::cos(psi_mid), s = std::sin(psi_mid);
  n.eta.x = k.eta.x + c * d(0) - s * d(1);
  n.eta.y = k.eta.y + s * d(0) + c * d(1);
  n.eta.psi = k.eta.psi + d(2);
  return n;
}

}  // namespace levelice
