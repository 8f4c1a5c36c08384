// The ship stepped by the Newmark iteration (engine/simulation.hpp,
// MODEL.md §6-8): the iteration count, open-water equilibria worked by hand,
// the sway-yaw coupling of M + A, a steady turn, energy signs, a short run
// in level ice, and the refusal of bad scenarios.
//
// "Open water": the ShipSimulation always lays an ice sheet ahead of the
// ship; test_scenarios.hpp puts its edge 10 km ahead, out of reach.
#include "levelice/engine/simulation.hpp"

#include "levelice/engine/forces.hpp"
#include "levelice/error.hpp"

#include "../support/test_scenarios.hpp"

#include <Eigen/LU>
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

using namespace levelice;
using levelice::test::level_ice_scenario;
using levelice::test::open_water_scenario;
using Catch::Matchers::Contains;

namespace {

constexpr double kPi = std::numbers::pi;

bool all_finite(const ShipSimulation& sim) {
  const KinematicState& s = sim.state();
  const ForceBuffers& f = sim.forces();
  return std::isfinite(s.eta.x) && std::isfinite(s.eta.y) && std::isfinite(s.eta.psi) &&
         s.nu.allFinite() && s.nu_dot.allFinite() && f.total.allFinite() &&
         f.ice_breaking.allFinite() && f.ice_displacing.allFinite() && f.propeller.allFinite() &&
         f.rudder.allFinite() && f.crossflow.allFinite() && f.coriolis.allFinite();
}

double kinetic_energy(const ShipSimulation& sim) {
  const Vec3& nu = sim.state().nu;
  return 0.5 * nu.dot(sim.mass_matrix() * nu);
}

/// Surge force in open water on a straight course (v = r = 0, rudders
/// amidships) at full power, written out by hand from MODEL.md §6 and the
/// slipstream formula of forces.hpp, independently of forces.cpp:
///   F1(u) = Tnet(u) - CD0 1/2 rho Ar Vf^2,
///   Tnet  = TB (1 - u/(3 vow) - 2/3 (u/vow)^2),
///   Vf^2  = u^2 + ks 8 (T(u)/n) / (rho pi Dp^2),  T(u) = TB (1 - u/(3 vow)).
/// It is a quadratic c0 + c1 u + c2 u^2.
struct SurgeQuadratic {
  double c0, c1, c2;
  double operator()(double u) const { return c0 + c1 * u + c2 * u * u; }
};

SurgeQuadratic surge_quadratic(const Scenario& sc) {
  const PropulsionParams& p = sc.ship.propulsion;
  const RudderParams& r = sc.ship.rudder;
  const double rho = sc.water.density;
  const double tb = p.bollard_pull, vow = p.open_water_speed;
  const double q = r.drag_cd0 * 0.5 * rho * r.area;   // drag per Vf^2
  const double s = r.slipstream_factor * 8.0 / (p.count * rho * kPi * p.diameter * p.diameter);
  // -q (u^2 + s TB (1 - u/(3 vow)))
  return {tb - q * s * tb, -tb / (3 * vow) + q * s * tb / (3 * vow), -(2.0 / 3.0) * tb / (vow * vow) - q};
}

/// The positive root of the quadratic (the open-water equilibrium speed).
double positive_root(const SurgeQuadratic& f) {
  return (-f.c1 - std::sqrt(f.c1 * f.c1 - 4 * f.c2 * f.c0)) / (2 * f.c2);
}

double negative_root(const SurgeQuadratic& f) {
  return (-f.c1 + std::sqrt(f.c1 * f.c1 - 4 * f.c2 * f.c0)) / (2 * f.c2);
}

/// The same equilibrium by bisection on the library's pure force functions
/// (net_thrust + rudder_forces at zero angle).
double equilibrium_by_bisection(const Scenario& sc) {
  const ShipModel& ship = sc.ship;
  auto f1 = [&](double u) {
    const double thrust = propeller_thrust(ship.propulsion, u, 1.0);
    const RudderState rs = rudder_forces(ship.rudder, ship.propulsion, sc.water, Twist2{u, 0, 0}, 0.0, thrust);
    return net_thrust(ship.propulsion, u, 1.0) + rs.tau(0);
  };
  double lo = 0.0, hi = ship.propulsion.open_water_speed;
  REQUIRE(f1(lo) > 0);
  REQUIRE(f1(hi) < 0);
  for (int i = 0; i < 200 && hi - lo > 1e-14; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f1(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Runs f, which must throw InputError naming `key`; returns its what().
std::string thrown_key(const std::function<void()>& f, const std::string& key) {
  try {
    f();
  } catch (const InputError& e) {
    CHECK(e.key() == key);
    CHECK(e.where() == "scenario");
    return e.what();
  }
  FAIL("no InputError thrown for " << key);
  return {};
}

}  // namespace

// ----------------------------------------------------------- the iteration

TEST_CASE("ShipSimulation converges in one pass when the forces do not change", "[simulation][iteration]") {
  // At rest with propulsion 0, rudders amidships and no Coriolis terms every
  // force is zero: thrust k TB (..) = 0, open-water resistance (2/3) TB 0 = 0,
  // rudder Vf = 0, cross-flow v = r = 0, ice far away.  The predictor
  // nu_dot(k+1) = nu_dot(k) = 0 is then exact and the first evaluation
  // already meets Eq. 35.
  Scenario sc = open_water_scenario(0.0, 0.05);
  sc.stepper.coriolis = false;
  ShipSimulation sim(sc);
  CHECK(sim.forces().total == Vec3::Zero());
  CHECK(sim.state().nu_dot == Vec3::Zero());
  for (int k = 0; k < 20; ++k) {
    sim.step();
    CHECK(sim.last_step().iterations == 1);
    CHECK(sim.last_step().converged);
    CHECK(sim.last_step().residual == 0.0);
  }
  CHECK(sim.counters().steps == 20);
  CHECK(sim.counters().iterations == 20);
  CHECK(sim.counters().nonconverged_steps == 0);
  CHECK(sim.state().eta.x == 0.0);
  CHECK(sim.state().eta.y == 0.0);
  CHECK(sim.state().eta.psi == 0.0);
  CHECK(sim.state().nu == Vec3::Zero());
  CHECK(sim.time() == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("ShipSimulation iterates state-dependent forces to the Newmark fixed point", "[simulation][iteration]") {
  // Full power from rest, rudders amidships: F1(u) = c0 + c1 u + c2 u^2
  // (surge_quadratic), v = r = 0 throughout.  The first step's fixed point
  // u1 = u0 + dt/2 (a0 + F1(u1)/m), m = M + A11, u0 = 0, a0 = F1(0)/m
  // is the root near 0 of
  //   (dt c2 / 2m) u1^2 + (dt c1 / 2m - 1) u1 + dt c0 / m = 0.
  // With dt = 0.05 the thrust changes by only a dt/(3 vow) ~ 6e-4 of itself
  // over a step, so a tight tolerance is needed to make it iterate.
  Scenario sc = open_water_scenario(1.0, 0.05);
  sc.stepper.tolerance = 1e-10;
  ShipSimulation sim(sc);
  const SurgeQuadratic f = surge_quadratic(sc);
  const double m = sc.ship.mass.mass + sc.ship.mass.a11;   // 6.669e6 kg
  const double dt = sc.stepper.dt;
  // a0 = F1(0)/m = 1 970 020 / 6.669e6 = 0.29540 m/s^2
  CHECK(sim.state().nu_dot(0) == Approx(f.c0 / m).epsilon(1e-12));
  CHECK(sim.state().nu_dot(0) == Approx(0.295399).epsilon(1e-5));

  sim.step();
  const double A = dt * f.c2 / (2 * m), B = dt * f.c1 / (2 * m) - 1, C = dt * f.c0 / m;
  // the small root, in the cancellation-free form 2C / (-B + sqrt(B^2 - 4AC))
  const double u1 = 2 * C / (-B + std::sqrt(B * B - 4 * A * C));
  // u1 ~ dt a0 = 0.01477 m/s
  CHECK(u1 == Approx(0.0147656).epsilon(1e-4));
  CHECK(sim.state().nu(0) == Approx(u1).epsilon(1e-13));
  CHECK(sim.state().nu(1) == 0.0);
  CHECK(sim.state().nu(2) == 0.0);
  CHECK(sim.last_step().iterations > 1);
  CHECK(sim.last_step().converged);
  CHECK(sim.last_step().residual < 1e-10);

  for (int k = 0; k < 200; ++k) {
    sim.step();
    CHECK(sim.last_step().iterations > 1);
    CHECK(sim.last_step().converged);
  }
  CHECK(sim.counters().nonconverged_steps == 0);
  CHECK(sim.counters().iterations > 2 * sim.counters().steps);
  INFO("iterations over " << sim.counters().steps << " steps: " << sim.counters().iterations);
  // the contraction factor is dt/(2m) |dF1/du| ~ 3e-4 (3.5 digits per pass):
  // 1e-10 needs about 3 passes per step, never near the cap
  CHECK(sim.counters().iterations <= 5 * sim.counters().steps);
}

TEST_CASE("ShipSimulation counts steps that do not converge", "[simulation][iteration]") {
  // max_iterations = 1 with a tolerance the first pass cannot meet (the
  // thrust changes by ~6e-4 of itself per step): every step is counted.
  Scenario sc = open_water_scenario(1.0, 0.05);
  sc.stepper.tolerance = 1e-6;
  sc.stepper.max_iterations = 1;
  ShipSimulation sim(sc);
  for (int k = 0; k < 10; ++k) sim.step();
  CHECK(sim.counters().nonconverged_steps == 10);
  CHECK_FALSE(sim.last_step().converged);
  CHECK(sim.last_step().iterations == 1);
  CHECK(sim.last_step().residual > 1e-6);
}

// ------------------------------------------------------------- open water

TEST_CASE("ShipSimulation thrust buffer at rest is the bollard pull", "[simulation][open_water]") {
  ShipSimulation sim(open_water_scenario(1.0, 0.05));
  // TB = 202 t x 9.81 = 1 981 620 N (paper Table 2), Tnet(0) = TB exactly
  CHECK(sim.forces().propeller(0) == 1981620.0);
  CHECK(sim.forces().propeller(1) == 0.0);
  CHECK(sim.forces().propeller(2) == 0.0);
  CHECK(sim.forces().ice() == Vec3::Zero());
}

TEST_CASE("ShipSimulation accelerates from rest to the open-water equilibrium", "[simulation][open_water]") {
  // Full power, rudders amidships, autopilot off, dt = 0.05 s.  The ship
  // stays on its course (v = r = 0 exactly: zero rudder lift, no cross-flow)
  // and u obeys m u' = F1(u) = c2 (u - u+)(u - u-), m = M + A11, a Riccati
  // equation with the closed-form solution
  //   (u - u+)/(u - u-) = (u+/u-) exp(c2 (u+ - u-) t / m).
  // Hand values (Table 2, Ar = 11.89 m^2, CD0 = 0.013, Dp = 4.1 m, 2 props):
  //   1/2 rho Ar CD0 = 79.2171 N s^2/m^2,  ks 8/(n rho pi Dp^2) = 7.38956e-5
  //   c0 = 1 970 020 N, c1 = -77 833.6 N s/m, c2 = -18 638.6 N s^2/m^2
  //   u+ = 8.402750 m/s (vow = 8.436889: the rudders' drag costs 0.034 m/s),
  //   u- = -12.5787 m/s, rate c2 (u+ - u-)/m = -0.058639 1/s (17 s).
  const Scenario sc = open_water_scenario(1.0, 0.05);
  const SurgeQuadratic f = surge_quadratic(sc);
  const double up = positive_root(f), um = negative_root(f);
  const double vow = sc.ship.propulsion.open_water_speed;
  CHECK(up == Approx(8.402750).epsilon(1e-6));
  CHECK(um == Approx(-12.5787).epsilon(1e-5));
  const double u_bisect = equilibrium_by_bisection(sc);
  CHECK(u_bisect == Approx(up).epsilon(1e-12));   // the pure functions agree with the hand formula
  const double m = sc.ship.mass.mass + sc.ship.mass.a11;
  const double rate = f.c2 * (up - um) / m;
  CHECK(rate == Approx(-0.058639).epsilon(1e-4));
  auto u_exact = [&](double t) {
    const double w = (up / um) * std::exp(rate * t);
    return (up - w * um) / (1 - w);
  };

  ShipSimulation sim(sc);
  const long n = 12000;   // 600 s
  double max_dev = 0;     // from the closed form over the first 60 s
  for (long k = 1; k <= n; ++k) {
    sim.step();
    if (k <= 1200) max_dev = std::max(max_dev, std::abs(sim.state().nu(0) - u_exact(sim.time())));
    if (k == 600) {   // t = 30 s, u = 6.23836 m/s (w = -0.66802 e^{-1.75918} = -0.11499)
      CHECK(sim.state().nu(0) == Approx(u_exact(30.0)).epsilon(1e-6));
      CHECK(sim.state().nu(0) == Approx(6.23836).epsilon(1e-5));
    }
  }
  INFO("max |u - u_exact| over 0..60 s: " << max_dev << " m/s");
  // trapezoid rule, global error O((rate dt)^2): measured 9.8e-7 m/s
  CHECK(max_dev < 1e-5);
  const KinematicState& s = sim.state();
  INFO("u(600 s) = " << s.nu(0) << " m/s, equilibrium " << up << ", vow " << vow);
  CHECK(std::abs(s.nu(0) - up) < 1e-3);
  CHECK(std::abs(s.nu(0) - u_bisect) < 1e-6);   // 35 time constants: fully settled
  CHECK(s.nu(0) < vow);
  CHECK(vow - s.nu(0) > 0.03);
  CHECK(s.nu(1) == 0.0);
  CHECK(s.nu(2) == 0.0);
  CHECK(s.eta.psi == 0.0);
  CHECK(s.eta.y == 0.0);
  CHECK(sim.counters().nonconverged_steps == 0);
  // at equilibrium the net thrust balances the rudders' drag
  CHECK(std::abs(sim.forces().total(0)) < 1e-4 * sc.ship.propulsion.bollard_pull);
  CHECK(sim.forces().propeller(0) == Approx(-sim.forces().rudder(0)).epsilon(1e-6));
  CHECK(sim.forces().propeller(0) > 0);
}

// -------------------------------------------------------------- coupling

TEST_CASE("ShipSimulation couples a pure sway force into yaw through A26", "[simulation][mass]") {
  // The rudders moved to x = 0 (F6 = F2 xr = 0) and put over 0.3 rad, at
  // rest with full power: the slipstream alone makes the flow, so the
  // generalized force is (F1, F2, 0): a pure sway force (surge is decoupled).
  // Hand values:
  //   Vf^2 = 8 (TB/2)/(rho pi Dp^2) = 146.433 m^2/s^2, q = 1/2 rho Vf^2 Ar = 892 308 N
  //   CL(0.3) = 2 pi 1.5 2.5/3.5^2 sin 0.3 = 0.568411, F2 = -CL q = -507 197 N
  //   (M + A)^-1 sway-yaw block, with (M + A22) = 11.34e6 kg,
  //   (I66 + A66) = 3.09e9 kg m^2, A26 = 1.77e7 kg m:
  //     det = 11.34e6 x 3.09e9 - (1.77e7)^2 = 3.50406e16 - 3.1329e14 = 3.472731e16
  //     inverse = 1/det [[3.09e9, -1.77e7], [-1.77e7, 11.34e6]]
  //   yaw accel = -A62 F2 / det = 1.77e7 x 507 197 / 3.472731e16 = +2.58511e-4 rad/s^2
  //   sway accel = (I66 + A66) F2 / det = -0.0451299 m/s^2
  // A sway force to starboard (F2 < 0) turns the bow to port (A26 > 0).
  Scenario sc = open_water_scenario(1.0, 0.05);
  sc.ship.rudder.x = 0.0;
  sc.controls.rudder = 0.3;
  ShipSimulation sim(sc);

  const Mat3& mass = sim.mass_matrix();
  CHECK(mass(1, 1) == 11.34e6);
  CHECK(mass(2, 2) == 3.09e9);
  CHECK(mass(1, 2) == 1.77e7);
  CHECK(mass(2, 1) == 1.77e7);
  const double det = 11.34e6 * 3.09e9 - 1.77e7 * 1.77e7;
  CHECK(det == Approx(3.472731e16).epsilon(1e-12));
  const Mat3 inv = mass.inverse();
  CHECK(inv(2, 1) == Approx(-1.77e7 / det).epsilon(1e-12));
  CHECK(inv(2, 1) == Approx(-5.096853e-10).epsilon(1e-6));
  CHECK(inv(1, 1) == Approx(3.09e9 / det).epsilon(1e-12));
  CHECK(inv(2, 2) == Approx(11.34e6 / det).epsilon(1e-12));

  const ForceBuffers& fb = sim.forces();
  CHECK(fb.total(2) == 0.0);
  CHECK(fb.total(1) == Approx(-507197.2).epsilon(1e-6));
  const double f2 = fb.total(1);
  const Vec3 acc = sim.state().nu_dot;
  CHECK(acc(2) == Approx(-1.77e7 * f2 / det).epsilon(1e-12));
  CHECK(acc(2) == Approx(2.58511e-4).epsilon(1e-5));
  CHECK(acc(2) > 0);
  CHECK(acc(1) == Approx(3.09e9 * f2 / det).epsilon(1e-12));
  CHECK(acc(1) == Approx(-0.0451299).epsilon(1e-5));
  CHECK(acc(0) == Approx(fb.total(0) / 6.669e6).epsilon(1e-12));
  CHECK(acc == (inv * Vec3(fb.total(0), f2, 0.0)));

  // and the motion follows: to starboard, bow to port
  sim.step();
  CHECK(sim.state().nu(1) < 0);
  CHECK(sim.state().nu(2) > 0);
  CHECK(sim.state().nu(2) == Approx(0.05 * 2.58511e-4).epsilon(1e-2));
}

// ------------------------------------------------------------------- turn

TEST_CASE("ShipSimulation settles to a steady port turn with the rudders hard over", "[simulation][turn]") {
  // Rudders at +45 deg (the limit) from u = 8 m/s at full power, open water,
  // dt = 0.05 s, 600 s.  A steady turn: constant yaw rate, and the ship's
  // E-frame track is a circle of radius |V_B| / r about a fixed centre.
  // Measured: r = 0.0979851 rad/s (5.614 deg/s), u = 0.6836 m/s,
  // v = -1.6700 m/s (drift angle -68 deg), radius 18.4 m, settled by ~200 s
  // (variation over 500-600 s 3e-13).  That is a spin rather than a ship's
  // turning circle (radius 0.25 Lpp): the model has no linear hull lift in
  // sway, only cross-flow drag (Eq. 22-23), so nothing balances the rudder
  // moment and the centripetal terms until the ship drifts sideways; the
  // surge Coriolis term (M + A22) v r + A26 r^2 = -1.69 MN then eats most of
  // the 1.92 MN thrust.  Not
  // asserted here (a property of the model, reported to the lead).
  Scenario sc = open_water_scenario(1.0, 0.05);
  sc.controls.rudder = kPi / 4;
  sc.initial.u = 8.0;
  ShipSimulation sim(sc);
  CHECK(sim.controls().rudder == kPi / 4);
  std::vector<double> r_last;
  bool finite = true;
  auto centre = [&] {
    const KinematicState& s = sim.state();
    const double sp = std::hypot(s.nu(0), s.nu(1)), course = s.eta.psi + std::atan2(s.nu(1), s.nu(0));
    const double radius = sp / s.nu(2);
    return Vec2(s.eta.x - radius * std::sin(course), s.eta.y + radius * std::cos(course));
  };
  Vec2 c500{0, 0};
  for (long k = 1; k <= 12000; ++k) {
    sim.step();
    finite = finite && all_finite(sim);
    if (k >= 10000) r_last.push_back(sim.state().nu(2));
    if (k == 10000) c500 = centre();
  }
  REQUIRE(finite);
  const auto [lo, hi] = std::minmax_element(r_last.begin(), r_last.end());
  const double r = sim.state().nu(2);
  const KinematicState& s = sim.state();
  const double radius = std::hypot(s.nu(0), s.nu(1)) / r;
  INFO("steady turn: r = " << r << " rad/s (" << r * 180 / kPi << " deg/s), u = " << s.nu(0)
                           << ", v = " << s.nu(1) << ", radius " << radius << " m, variation "
                           << (*hi - *lo) / r);
  CHECK(r > 0);
  CHECK((*hi - *lo) / std::abs(r) < 1e-3);
  CHECK(s.nu(1) < 0);                 // drifting outward (to starboard) in a port turn
  CHECK(s.nu(0) > 0);
  CHECK(s.nu(0) < sc.initial.u);      // the turn costs speed
  CHECK(s.nu_dot.head<2>().norm() < 1e-5);
  CHECK(std::abs(s.nu_dot(2)) < 1e-8);
  CHECK((centre() - c500).norm() < 1e-3 * radius);   // a circle about a fixed centre
  CHECK(sim.counters().nonconverged_steps == 0);
}

// ----------------------------------------------------------------- energy

TEST_CASE("ShipSimulation coasting loses kinetic energy and every water force dissipates", "[simulation][energy]") {
  // Propulsion off (k = 0), rudders at zero angle, no ice, from
  // (u, v, r) = (6 m/s, 0.5 m/s, 0.02 rad/s), dt = 0.05 s, 300 s.
  // KE = 1/2 nu^T (M + A) nu must not increase; the power nu . F of the
  // cross-flow, rudder and propeller (at k = 0 only the open-water
  // resistance) buffers is <= 0, the Coriolis power is zero (round-off).
  // Discrete energy balance of the trapezoid rule (Eq. 29), exact:
  //   KE(k+1) - KE(k) = dt/4 (nu(k) + nu(k+1)) . (tau(k) + tau(k+1)).
  Scenario sc = open_water_scenario(0.0, 0.05);
  sc.initial.u = 6.0;
  sc.initial.v = 0.5;
  sc.initial.r = 0.02;
  ShipSimulation sim(sc);
  const double dt = sc.stepper.dt;
  const double ke0 = kinetic_energy(sim);
  // KE0 = 1/2 (6.669e6 36 + 11.34e6 0.25 + 3.09e9 4e-4 + 2 1.77e7 0.5 0.02)
  //     = 1/2 (2.40084e8 + 2.835e6 + 1.236e6 + 3.54e5) = 1.222545e8 J
  CHECK(ke0 == Approx(1.222545e8).epsilon(1e-14));
  double ke = ke0;
  int increases = 0, positive_power = 0, coriolis_power = 0, balance_off = 0;
  double worst_balance = 0, worst_coriolis = 0;
  auto power_ok = [&](const ForceBuffers& f, const Vec3& nu) {
    const double scale = 1e-12 * nu.norm();
    bool ok = nu.dot(f.crossflow) <= scale * f.crossflow.norm();
    ok = ok && nu.dot(f.rudder) <= scale * f.rudder.norm();
    ok = ok && nu.dot(f.propeller) <= scale * f.propeller.norm();
    ok = ok && nu.dot(f.rudder) < 0 && nu.dot(f.propeller) < 0;   // not vacuous: drag acts
    return ok;
  };
  CHECK(power_ok(sim.forces(), sim.state().nu));
  for (long k = 1; k <= 6000; ++k) {
    const Vec3 nu0 = sim.state().nu, tau0 = sim.forces().total;
    sim.step();
    const Vec3& nu = sim.state().nu;
    const ForceBuffers& f = sim.forces();
    const double ke1 = kinetic_energy(sim);
    if (ke1 > ke * (1 + 1e-9)) ++increases;
    if (!power_ok(f, nu)) ++positive_power;
    // The buffers are those of the last Newmark iterate, whose trial state
    // differs from state() by the last correction (relative ~1e-6 here), so
    // the Coriolis power of the buffer at state().nu is ~0 to that order.
    const double pc = std::abs(nu.dot(f.coriolis)) / (nu.norm() * f.coriolis.norm());
    worst_coriolis = std::max(worst_coriolis, pc);
    if (pc > 1e-6) ++coriolis_power;
    const double work = dt / 4 * (nu0 + nu).dot(tau0 + f.total);
    const double off = std::abs((ke1 - ke) - work) / std::abs(work);
    worst_balance = std::max(worst_balance, off);
    if (off > 1e-6) ++balance_off;
    ke = ke1;
  }
  INFO("KE " << ke0 << " -> " << ke << " J, worst relative energy-balance mismatch " << worst_balance
              << ", worst relative Coriolis power " << worst_coriolis);
  CHECK(increases == 0);
  CHECK(positive_power == 0);
  CHECK(coriolis_power == 0);
  CHECK(balance_off == 0);
  CHECK(ke < 0.2 * ke0);   // it really coasts down
  CHECK(all_finite(sim));
  CHECK(sim.state().nu(0) > 0);
}

// -------------------------------------------------------------------- ice

TEST_CASE("ShipSimulation runs into 0.6 m level ice and breaks it", "[simulation][ice]") {
  // Smoke test of the ice coupling, kept short for CI: the Tor Viking-like
  // hull at full power enters 0.6 m ice (Table 1 ice, edge 2 m ahead) at
  // 5.5 m/s, dt = 0.01 s, 30 s.
  //
  // What the model does here (measured): the displacing force ramps in over
  // one waterline length past the initial edge (ship_forces.hpp), so for the
  // first ~12 s the ice resistance is below the net thrust (990 kN at
  // 5.5 m/s) and the ship speeds up to ~6.07 m/s; with the ice fully under
  // the hull (mean 20-30 s: breaking ~470 kN + displacing ~514 kN) it slows
  // again, to 5.72 m/s at 30 s (below 5.5 m/s only after ~34 s, 4.5 m/s at
  // 60 s).  So the check is against the same start in open water, whose
  // closed form (see the open-water test) gives u(30 s) = 7.83829 m/s
  // (w = (5.5 - u+)/(5.5 - u-) e^{-1.75918} = -0.160562 x 0.172186 = -0.027647).
  const Scenario sc = level_ice_scenario(5.5, 0.01);
  REQUIRE(sc.ice.thickness == 0.6);
  const SurgeQuadratic f = surge_quadratic(sc);
  const double up = positive_root(f), um = negative_root(f);
  const double m = sc.ship.mass.mass + sc.ship.mass.a11;
  const double w = (5.5 - up) / (5.5 - um) * std::exp(f.c2 * (up - um) / m * 30.0);
  const double u_open = (up - w * um) / (1 - w);
  CHECK(u_open == Approx(7.83829).epsilon(1e-5));

  ShipSimulation sim(sc);
  const auto t0 = std::chrono::steady_clock::now();
  bool finite = true;
  double max_ice = 0, mean_ice = 0;
  for (int k = 1; k <= 3000; ++k) {
    sim.step();
    finite = finite && all_finite(sim);
    max_ice = std::max(max_ice, -sim.forces().ice()(0));
    if (k > 2000) mean_ice += -sim.forces().ice()(0) / 1000.0;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const RunCounters& c = sim.counters();
  const KinematicState& s = sim.state();
  WARN("ice smoke test: " << secs << " s wall, u(30 s) = " << s.nu(0) << " m/s (open water "
                          << u_open << "), psi = " << s.eta.psi << " rad, breaks " << c.breaks
                          << " (located " << c.located_breaks << "), nonconverged steps "
                          << c.nonconverged_steps << " of " << c.steps << ", iterations "
                          << c.iterations << ", mean ice surge force 20-30 s " << mean_ice
                          << " N, max " << max_ice << " N");
  CHECK(finite);
  CHECK(s.nu(0) < u_open - 1.0);   // the ice costs well over 1 m/s in 30 s
  CHECK(s.nu(0) > 3.0);            // and does not stop the ship
  CHECK(c.breaks > 0);
  CHECK(c.located_breaks > 0);
  CHECK(s.eta.x > 150.0);          // it went well into the ice
  CHECK(mean_ice > 5e5);           // more than the displacing force alone at ~5 m/s
  CHECK(max_ice > 1e6);
  CHECK(c.nonconverged_steps <= c.steps / 100);
  // the stem is > LWL inside the edge: the displacing force is fully on,
  // Rs (1 + 9.4 |v_rel| / sqrt(g LWL)) against v_rel (Eq. 14-15; still ice)
  const double lwl = sc.ship.dims.lwl;
  const double vrel = s.nu.head<2>().norm();
  const double fd = sim.submersion_resistance() * (1 + 9.4 * vrel / std::sqrt(sc.water.gravity * lwl));
  const Vec3& d = sim.forces().ice_displacing;
  CHECK(d.head<2>().norm() == Approx(fd).epsilon(1e-6));
  CHECK(d(0) * s.nu(0) + d(1) * s.nu(1) == Approx(-fd * vrel).epsilon(1e-6));
  CHECK(d(2) == 0.0);
}

// ------------------------------------------------------------ bad input

TEST_CASE("ShipSimulation refuses bad scenarios with the key", "[simulation][input]") {
  {
    Scenario sc = open_water_scenario();
    sc.ship.mass.mass = 0.0;
    CHECK_THAT(thrown_key([&] { ShipSimulation s(sc); }, "mass.mass"), Contains("mass.mass"));
    sc.ship.mass.mass = -5.79e6;
    thrown_key([&] { ShipSimulation s(sc); }, "mass.mass");
  }
  {
    // (M + A22)(I66 + A66) = 3.50406e16 kg^2 m^2: |A26| must be < 1.8719e8 kg m
    Scenario sc = open_water_scenario();
    sc.ship.mass.a26 = 2e8;
    CHECK_THAT(thrown_key([&] { ShipSimulation s(sc); }, "mass"), Contains("positive definite"));
    sc.ship.mass.a26 = -2e8;
    thrown_key([&] { ShipSimulation s(sc); }, "mass");
    sc.ship.mass.a26 = 1.8e8;   // just inside: accepted
    CHECK_NOTHROW(ShipSimulation(sc));
  }
  {
    Scenario sc = open_water_scenario();
    sc.stepper.dt = 0.0;
    CHECK_THAT(thrown_key([&] { ShipSimulation s(sc); }, "stepper.dt"), Contains("in [1e-06, 0.1] s"));
    sc.stepper.dt = -0.01;
    thrown_key([&] { ShipSimulation s(sc); }, "stepper.dt");
  }
  {
    Scenario sc = open_water_scenario();
    sc.stepper.tolerance = 0.0;
    CHECK_THAT(thrown_key([&] { ShipSimulation s(sc); }, "stepper.tolerance"), Contains("Eq. 35"));
    sc.stepper.tolerance = -1e-3;
    thrown_key([&] { ShipSimulation s(sc); }, "stepper.tolerance");
  }
  {
    Scenario sc = open_water_scenario();
    sc.controls.rudder = sc.ship.rudder.max_angle + 0.01;   // 45.57 deg > 45 deg
    CHECK_THAT(thrown_key([&] { ShipSimulation s(sc); }, "controls.rudder_deg"), Contains("45"));
    sc.controls.rudder = -(sc.ship.rudder.max_angle + 0.01);
    thrown_key([&] { ShipSimulation s(sc); }, "controls.rudder_deg");
    sc.controls.rudder = sc.ship.rudder.max_angle;   // exactly the limit: accepted
    CHECK_NOTHROW(ShipSimulation(sc));
  }
  {
    Scenario sc = open_water_scenario();
    sc.ship.hull.reset();
    thrown_key([&] { ShipSimulation s(sc); }, "hull.waterline");
  }
}

TEST_CASE("forgetting far ice and the stage clock change nothing in a run", "[simulation][fast]") {
  // 40 s at 5.5 m/s: the ship leaves the first 100 m of its channel behind
  Scenario sc = level_ice_scenario(5.5, 0.005);
  sc.sheet.forget_distance = 0;   // keep everything
  Scenario forget = sc;
  forget.sheet.forget_distance = 100;
  ShipSimulation a(sc), b(forget);
  b.set_timing(false);
  for (int k = 0; k < 8000; ++k) {
    a.step();
    b.step();
  }
  const KinematicState& sa = a.state();
  const KinematicState& sb = b.state();
  CHECK(sa.eta.x == sb.eta.x);
  CHECK(sa.eta.y == sb.eta.y);
  CHECK(sa.eta.psi == sb.eta.psi);
  CHECK(sa.nu == sb.nu);
  CHECK(a.forces().total == b.forces().total);
  CHECK(a.counters().breaks == b.counters().breaks);
  CHECK(a.counters().breaks > 500);
  CHECK(sa.eta.x > 200);
  // b forgot detail, a did not
  CHECK(b.profile().ice.forgotten_nodes > 1000);
  CHECK(b.ice()->edge().node_count() + 1000 < a.ice()->edge().node_count());
  // the profile: counters count, the clock ran only in a
  const StepProfile pa = a.profile(), pb = b.profile();
  CHECK(pa.steps == 8000);
  CHECK(pa.evaluations == pa.ice.evaluations);
  CHECK(pa.evaluations >= a.counters().iterations);
  CHECK(pa.evaluations == pb.evaluations);
  CHECK(pa.step_s > 0);
  CHECK(pa.ice.contacts_s > 0);
  CHECK(pa.step_s >= pa.iterate_s + pa.ice.commit_s);
  CHECK(pb.step_s == 0);
  CHECK(pb.ice.contacts_s < 0.01 * pa.ice.contacts_s);   // (the constructor's evaluation only)
}

TEST_CASE("a located break is committed at its failure load from a converged sub-step", "[simulation][ice]") {
  // The sub-steps that locate a failure are evaluated once each, and the
  // whole step only until an evaluation shows it (MODEL.md decision 14):
  // the one committed must still meet Eq. 35, and the wedge leave at
  // FV >= Pf, within the break tolerance of it unless the bracket closed
  // first (a failure load crossed by a jump, as a node enters the contact).
  const Scenario sc = level_ice_scenario(5.5, 0.01);
  ShipSimulation sim(sc);
  const double tol = sc.stepper.break_tolerance;
  REQUIRE(tol > 0);
  long located = 0, breaks = 0, within = 0;
  for (int k = 0; k < 1500; ++k) {
    sim.step();
    const StepStats& st = sim.last_step();
    if (st.located_breaks == 0) continue;
    located += st.located_breaks;
    CHECK(st.converged);
    CHECK(st.residual < sc.stepper.tolerance);
    for (const BreakEvent& e : sim.last_step_breaks()) {
      ++breaks;
      CHECK(e.vertical_force >= e.failure_load);
      if (e.vertical_force <= (1 + tol + 1e-4) * e.failure_load) ++within;
    }
  }
  WARN("located " << located << ", breaks " << breaks << ", within the tolerance " << within);
  CHECK(located > 100);
  CHECK(sim.counters().nonconverged_steps == 0);
  CHECK(within > breaks / 2);
}

TEST_CASE("last_step_breaks holds the step's bending failures, and only them", "[simulation][fast]") {
  // 5 s into 0.6 m ice at 5.5 m/s: many breaks, each reported by exactly the
  // step whose time span (t - dt, t] holds its (located) failure time
  const Scenario sc = level_ice_scenario(5.5, 0.005);
  ShipSimulation sim(sc);
  std::size_t reported = 0, steps_with_breaks = 0;
  for (int k = 0; k < 1000; ++k) {
    sim.step();
    const std::vector<BreakEvent>& b = sim.last_step_breaks();
    CHECK(b.size() == sim.last_step().breaks);
    for (const BreakEvent& e : b) {
      CHECK(e.time > sim.time() - sim.dt() - 1e-12);
      CHECK(e.time <= sim.time() + 1e-12);
    }
    reported += b.size();
    if (!b.empty()) ++steps_with_breaks;
  }
  CHECK(reported == static_cast<std::size_t>(sim.counters().breaks));
  CHECK(reported > 50);
  CHECK(steps_with_breaks < 1000);   // cleared at the start of every step
  CHECK(sim.ice()->pending_breaks().empty());
}
