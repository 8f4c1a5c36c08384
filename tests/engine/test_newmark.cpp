// Newmark integration with lambda = 1/2, beta = 1/6 (engine/newmark.hpp,
// MODEL.md §8, Eq. 29-30): it is the linear-acceleration method, so it is
// exact (to round-off) for any motion whose acceleration is linear in time
// within each step; a steady turn, integrated with the mid-step heading,
// lands exactly on the vertices of a regular polygon.
#include "levelice/engine/newmark.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace levelice;

namespace {

/// |a - b| <= rel * max(|b|, floor)
bool close(double a, double b, double rel, double floor = 1e-300) {
  return std::abs(a - b) <= rel * std::max(std::abs(b), floor);
}

}  // namespace

TEST_CASE("newmark_advance is exact for a constant acceleration from rest", "[newmark]") {
  // nu_dot = (0.3, -0.2, 0) m/s^2 from rest at heading 0: no rotation, so
  // x = 0.3 t^2/2, y = -0.2 t^2/2, u = 0.3 t, v = -0.2 t.
  const Vec3 a(0.3, -0.2, 0.0);
  const double dt = 0.01;
  const int n = 1000;   // t = 10 s: x = 15 m, y = -10 m
  KinematicState s;
  s.nu_dot = a;
  for (int k = 0; k < n; ++k) s = newmark_advance(s, a, dt);
  const double t = n * dt;
  CHECK(close(s.eta.x, 0.3 * t * t / 2, 1e-12));
  CHECK(close(s.eta.y, -0.2 * t * t / 2, 1e-12));
  CHECK(s.eta.psi == 0.0);
  CHECK(close(s.nu(0), 0.3 * t, 1e-12));
  CHECK(close(s.nu(1), -0.2 * t, 1e-12));
  CHECK(s.nu(2) == 0.0);
  CHECK(s.nu_dot == a);
  CHECK(s.eta.x == Approx(15.0).epsilon(1e-12));
  CHECK(s.eta.y == Approx(-10.0).epsilon(1e-12));
}

TEST_CASE("newmark_advance rotates a constant body acceleration into E with a fixed heading", "[newmark]") {
  // psi = 0.7 rad, r = 0: the body frame does not turn, so the E-frame
  // displacement is R(0.7) (a t^2/2).
  const Vec3 a(0.3, -0.2, 0.0);
  const double psi0 = 0.7, dt = 0.02;
  const int n = 500;   // 10 s
  KinematicState s;
  s.eta = Pose2{100.0, -50.0, psi0};
  s.nu_dot = a;
  for (int k = 0; k < n; ++k) s = newmark_advance(s, a, dt);
  const double t = n * dt, dx = 0.3 * t * t / 2, dy = -0.2 * t * t / 2;
  const double c = std::cos(psi0), sn = std::sin(psi0);
  CHECK(s.eta.x == Approx(100.0 + c * dx - sn * dy).epsilon(1e-12));
  CHECK(s.eta.y == Approx(-50.0 + sn * dx + c * dy).epsilon(1e-12));
  CHECK(s.eta.psi == psi0);
}

TEST_CASE("newmark_advance is exact for a constant yaw acceleration", "[newmark]") {
  // r' = 1e-3 rad/s^2 from rest: psi = r' t^2/2, r = r' t, no translation.
  const Vec3 a(0.0, 0.0, 1e-3);
  const double dt = 0.05;
  const int n = 800;   // 40 s: psi = 0.8 rad
  KinematicState s;
  s.nu_dot = a;
  for (int k = 0; k < n; ++k) s = newmark_advance(s, a, dt);
  const double t = n * dt;
  CHECK(close(s.eta.psi, 1e-3 * t * t / 2, 1e-12));
  CHECK(s.eta.psi == Approx(0.8).epsilon(1e-12));
  CHECK(close(s.nu(2), 1e-3 * t, 1e-12));
  CHECK(s.eta.x == 0.0);
  CHECK(s.eta.y == 0.0);
}

TEST_CASE("newmark_advance is exact for a linearly varying acceleration", "[newmark]") {
  // a(t) = a0 + j t, fed exactly at each step end, with an initial velocity
  // nu0, heading 0, no yaw:
  //   nu(t) = nu0 + a0 t + j t^2/2,  x(t) = nu0 t + a0 t^2/2 + j t^3/6.
  // (Eq. 29 is the trapezoid rule, exact for a linear a; Eq. 30's
  //  1/3 a(k) + 1/6 a(k+1) = a(k)/2 + j dt/6 reproduces the cubic term.)
  const Vec3 nu0(1.5, -0.25, 0.0);
  const Vec3 a0(0.2, 0.1, 0.0);
  const Vec3 j(0.03, -0.02, 0.0);
  const double dt = 0.05;
  const int n = 400;   // 20 s
  KinematicState s;
  s.nu = nu0;
  s.nu_dot = a0;
  for (int k = 0; k < n; ++k) s = newmark_advance(s, a0 + j * ((k + 1) * dt), dt);
  const double t = n * dt;
  const Vec3 nu = nu0 + a0 * t + j * (t * t / 2);
  const Vec3 d = nu0 * t + a0 * (t * t / 2) + j * (t * t * t / 6);
  // x = 1.5*20 + 0.2*200 + 0.03*8000/6 = 30 + 40 + 40 = 110 m
  // y = -0.25*20 + 0.1*200 - 0.02*8000/6 = -5 + 20 - 26.667 = -11.667 m
  CHECK(d(0) == Approx(110.0).epsilon(1e-14));
  CHECK(close(s.eta.x, d(0), 1e-12));
  CHECK(close(s.eta.y, d(1), 1e-12));
  CHECK(close(s.nu(0), nu(0), 1e-12));
  CHECK(close(s.nu(1), nu(1), 1e-12));
  CHECK(s.eta.psi == 0.0);
  // and in yaw alone: psi = r0 t + r'0 t^2/2 + j_r t^3/6
  KinematicState y;
  y.nu = Vec3(0, 0, 0.01);
  y.nu_dot = Vec3(0, 0, -2e-4);
  for (int k = 0; k < n; ++k) y = newmark_advance(y, Vec3(0, 0, -2e-4 + 3e-5 * (k + 1) * dt), dt);
  const double psi = 0.01 * t - 2e-4 * t * t / 2 + 3e-5 * t * t * t / 6;   // 0.2 - 0.04 + 0.04 = 0.2
  CHECK(close(y.eta.psi, psi, 1e-12));
  CHECK(close(y.nu(2), 0.01 - 2e-4 * t + 3e-5 * t * t / 2, 1e-12));
}

TEST_CASE("newmark_advance of a steady turn lands on the vertices of a regular polygon", "[newmark]") {
  // nu = (U, V, r) constant, nu_dot = 0.  Each step moves h (U, V) in the
  // body frame, rotated into E with the mid-step heading psi(k) + r h/2:
  // chords of length h sqrt(U^2 + V^2) turning by theta = r h, i.e. a regular
  // polygon inscribed in a circle of radius R' = h |V_B| / (2 sin(theta/2)).
  // From the origin at heading psi0, with drift angle beta = atan2(V, U):
  //   x_n = R' (sin(psi0 + beta + n theta) - sin(psi0 + beta)),
  //   y_n = R' (cos(psi0 + beta) - cos(psi0 + beta + n theta)).
  // (Rotating with psi(k) alone would put the vertices on a circle whose
  // centre drifts by R theta/2 per turn.)  R' -> U/r as h -> 0.
  const double U = 5.0, V = 0.5, r = 0.02, h = 0.05, psi0 = 0.3;
  const int n = 2000;   // 100 s, 2 rad
  KinematicState s;
  s.eta.psi = psi0;
  s.nu = Vec3(U, V, r);
  for (int k = 0; k < n; ++k) s = newmark_advance(s, Vec3::Zero(), h);
  const double theta = r * h, beta = std::atan2(V, U), sp = std::hypot(U, V);
  const double rp = h * sp / (2 * std::sin(theta / 2));
  // R' = 0.05 * 5.02494 / (2 sin(5e-4)) = 251.2473 m, vs U_total / r = 251.2469 m
  CHECK(rp == Approx(sp / r).epsilon(1e-7));
  CHECK(rp / (sp / r) - 1 == Approx(theta * theta / 24).epsilon(1e-3));
  const double ph = psi0 + beta;
  CHECK(std::abs(s.eta.x - rp * (std::sin(ph + n * theta) - std::sin(ph))) < 1e-9 * rp);
  CHECK(std::abs(s.eta.y - rp * (std::cos(ph) - std::cos(ph + n * theta))) < 1e-9 * rp);
  CHECK(close(s.eta.psi, psi0 + n * theta, 1e-12));
  CHECK(s.nu == Vec3(U, V, r));
}
