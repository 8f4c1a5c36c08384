// Newmark integration with lambda = 1/2, beta = 1/6 (engine/newmark.hpp,
// MODEL.md §8, Eq. 29-30): it is the linear-acceleration method, so it is
// exact (to round-off) for any motion whose acceleration is linear in time
// within each step; a steady turn, integrated with the mid-step heading,
// lands exactly on the vertices of a regular polygon.
#include "levelice/engine/newmark.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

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

// ---------------------------------------------------------------------------
// The step's iteration (iterate_force, Eq. 35 with Aitken relaxation): on
// linear maps G(x) = lambda x + b the fixed point is b / (1 - lambda), and
// Aitken's second update lands on it exactly (w = 1 / (1 - lambda)) where the
// plain iteration x <- G(x) contracts slowly, oscillates for ever
// (lambda = -1) or diverges (lambda < -1).

namespace {

constexpr double kLpp = 80.0;

/// evaluations the plain iteration needs (max + 1: never)
int plain_iterations(double lambda, const Vec3& b, const Vec3& x0, int max) {
  Vec3 x = x0;
  for (int i = 0; i < max; ++i) {
    const Vec3 tau = lambda * x + b;
    const double scale = std::max({force_norm(tau, kLpp), force_norm(x, kLpp), 1.0});
    if (force_norm(tau - x, kLpp) / scale < 1e-3) return i + 1;
    x = tau;
  }
  return max + 1;
}

}  // namespace

TEST_CASE("iterate_force: Aitken finds the fixed point of a linear force law the plain iteration misses",
          "[newmark][iteration]") {
  const Vec3 b(1.2e6, -3.0e5, 4.0e7);   // N, N, N m
  const Vec3 x0(0.0, 0.0, 0.0);
  for (const double lambda : {0.5, -0.5, -1.0, -1.5, -3.0}) {
    CAPTURE(lambda);
    const Vec3 fixed = b / (1.0 - lambda);
    const ForceIteration it =
        iterate_force(x0, kLpp, 1e-3, 30, [&](const Vec3& x, int) { return Vec3(lambda * x + b); });
    CHECK(it.converged);
    CHECK(it.iterations <= 3);   // x0, G(x0), then the exact fixed point
    CHECK(force_norm(it.force - fixed, kLpp) < 1e-3 * force_norm(fixed, kLpp));
    if (lambda <= -1.0) CHECK(plain_iterations(lambda, b, x0, 30) == 31);   // never converges
  }
  // a slow contraction: the factor 1/(1 - 0.95) = 20 is kept at 4, still far
  // fewer evaluations than the plain iteration's
  const ForceIteration slow =
      iterate_force(x0, kLpp, 1e-3, 60, [&](const Vec3& x, int) { return Vec3(0.95 * x + b); });
  CHECK(slow.converged);
  CHECK(force_norm(slow.force - b / 0.05, kLpp) < 2e-2 * force_norm(b / 0.05, kLpp));
  CHECK(plain_iterations(0.95, b, x0, 300) > 3 * slow.iterations);   // 78 against 20
}

TEST_CASE("iterate_force: a force that does not depend on the state converges at once", "[newmark][iteration]") {
  const Vec3 b(5.0e5, 1.0e4, -2.0e6);
  int calls = 0;
  // the predictor already right: one evaluation
  ForceIteration it = iterate_force(b, kLpp, 1e-3, 30, [&](const Vec3&, int) { ++calls; return b; });
  CHECK(it.converged);
  CHECK(it.iterations == 1);
  CHECK(calls == 1);
  // a wrong predictor: the second trial uses G(x0) itself, bit for bit
  std::vector<Vec3> seen;
  it = iterate_force(Vec3::Zero(), kLpp, 1e-3, 30, [&](const Vec3& x, int i) {
    CHECK(i == static_cast<int>(seen.size()));
    seen.push_back(x);
    return b;
  });
  CHECK(it.converged);
  CHECK(it.iterations == 2);
  REQUIRE(seen.size() == 2);
  CHECK(seen[1] == b);
  CHECK(it.force == b);
  CHECK(it.residual == 0.0);
}

TEST_CASE("iterate_force: a small contraction is the plain iteration, bit for bit", "[newmark][iteration]") {
  // |lambda| << 1: converges at the second or third evaluation, every trial
  // force the plain iterate G(x_{i-1}) (w stays 1 until the third update)
  const Vec3 b(7.5e5, -2.5e5, 1.0e7);
  const double lambda = 2e-3;
  std::vector<Vec3> seen;
  const ForceIteration it = iterate_force(Vec3::Zero(), kLpp, 1e-3, 30, [&](const Vec3& x, int) {
    seen.push_back(x);
    return Vec3(lambda * x + b);
  });
  CHECK(it.converged);
  REQUIRE(seen.size() >= 2);
  CHECK(seen[1] == Vec3(lambda * seen[0] + b));
  CHECK(it.iterations == plain_iterations(lambda, b, Vec3::Zero(), 30));
}

TEST_CASE("iterate_force: a force that jumps has no fixed point and is reported as not converged",
          "[newmark][iteration]") {
  // a contact that is on below x = 1 MN and off above it: G jumps by 2 MN
  const ForceIteration it = iterate_force(Vec3::Zero(), kLpp, 1e-3, 30, [&](const Vec3& x, int) {
    return Vec3(x(0) < 1.0e6 ? 2.0e6 : 0.0, 0.0, 0.0);
  });
  CHECK_FALSE(it.converged);
  CHECK(it.iterations == 30);
  CHECK(std::isfinite(it.residual));
  CHECK(it.residual > 1e-3);
  CHECK((it.force(0) == 0.0 || it.force(0) == 2.0e6));
}

TEST_CASE("iterate_force: Eq. 35 weighs the yaw moment by 1 / Lpp", "[newmark][iteration]") {
  // the moment differs from the predictor's by 50 N m: 50 / Lpp = 0.625 N in
  // the norm, below 1e-3 of a 1 kN force only through that weight (50 N
  // unweighted would be 5e-2 of it)
  int n = 0;
  const ForceIteration it = iterate_force(Vec3(1000.0, 0.0, 0.0), kLpp, 1e-3, 5, [&](const Vec3&, int) {
    ++n;
    return Vec3(1000.0, 0.0, 50.0 * n);
  });
  CHECK(it.converged);
  CHECK(it.iterations == 1);
  CHECK(it.residual == Approx(50.0 / kLpp / std::hypot(1000.0, 50.0 / kLpp)));
}
