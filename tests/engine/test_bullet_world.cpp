// The standalone world (engine/bullet_world.hpp): the action advances the
// ship by one Newmark step per Bullet substep of dt, however the world is
// stepped; the kinematic body mirrors the state.  Substeps other than dt and
// the attached API: test_attached_ship.cpp.
#include "levelice/engine/bullet_world.hpp"

#include "../support/test_scenarios.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

using namespace levelice;
using levelice::test::level_ice_scenario;
using levelice::test::open_water_scenario;

namespace {

constexpr double kPi = std::numbers::pi;

/// A scenario where every state component moves and the ice is hit within
/// 0.4 s: 5.5 m/s, rudders at 0.2 rad, the 0.6 m ice edge 0.3 m ahead,
/// dt = 0.01 s.
Scenario busy_scenario() {
  Scenario sc = level_ice_scenario(5.5, 0.01, 0.3);
  sc.controls.rudder = 0.2;
  sc.initial.v = 0.1;
  sc.initial.r = 0.005;
  return sc;
}

/// Yaw of a rotation about z.
double yaw_of(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  return 2.0 * std::atan2(static_cast<double>(q.z()), static_cast<double>(q.w()));
}

double wrap(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

TEST_CASE("StandaloneWorld gives the same state however the Bullet step is split", "[bullet]") {
  // 40 steps of dt = 0.01 s: (a) 40 x stepSimulation(dt, 0), (b) 20 calls of
  // 2 substeps, (c) 10 calls of 4.  The action runs the one Newmark step per
  // substep with the stepper's double dt, so the states must be identical,
  // bit for bit.  (Float accumulation: 2 f(0.01) and 4 f(0.01) are exact
  // float multiples, so m_localTime returns to 0 after every call.)
  const Scenario sc = busy_scenario();
  StandaloneWorld a(sc), b(sc), c(sc);
  for (int i = 0; i < 40; ++i) a.step();
  b.step_with_substeps(20, 2);
  c.step_with_substeps(10, 4);
  INFO("substeps a " << a.action().substeps() << ", b " << b.action().substeps() << ", c "
                     << c.action().substeps());
  CHECK(a.action().substeps() == 40);
  CHECK(b.action().substeps() == 40);
  CHECK(c.action().substeps() == 40);
  CHECK(a.simulation().counters().steps == 40);
  for (const StandaloneWorld* w : {&b, &c}) {
    const KinematicState& s = w->simulation().state();
    const KinematicState& ref = a.simulation().state();
    CHECK(s.eta.x == ref.eta.x);
    CHECK(s.eta.y == ref.eta.y);
    CHECK(s.eta.psi == ref.eta.psi);
    CHECK(s.nu(0) == ref.nu(0));
    CHECK(s.nu(1) == ref.nu(1));
    CHECK(s.nu(2) == ref.nu(2));
    CHECK(w->simulation().counters().breaks == a.simulation().counters().breaks);
  }
  // the run did something: it moved and met the ice
  const KinematicState& s = a.simulation().state();
  CHECK(s.eta.x > 2.0);
  CHECK(s.eta.psi != 0.0);
  CHECK(a.simulation().forces().ice().norm() > 0);
  CHECK(a.simulation().time() == Approx(0.4).epsilon(1e-14));
}

TEST_CASE("StandaloneWorld runs the same code path as a bare ShipSimulation", "[bullet]") {
  const Scenario sc = busy_scenario();
  StandaloneWorld w(sc);
  ShipSimulation sim(sc);
  for (int i = 0; i < 40; ++i) {
    w.step();
    sim.step();
  }
  const KinematicState& a = w.simulation().state();
  const KinematicState& b = sim.state();
  CHECK(a.eta.x == b.eta.x);
  CHECK(a.eta.y == b.eta.y);
  CHECK(a.eta.psi == b.eta.psi);
  CHECK(a.nu == b.nu);
  CHECK(a.nu_dot == b.nu_dot);
  CHECK(w.simulation().counters().iterations == sim.counters().iterations);
}

TEST_CASE("StandaloneWorld keeps no log of breaks and its memory does not grow with them", "[bullet]") {
  // the busy scenario breaks ice within 0.4 s; each step's breaks are still
  // there for the run's observer (last_step_breaks)
  const Scenario sc = busy_scenario();
  StandaloneWorld w(sc);
  long seen = 0;
  for (int i = 0; i < 200; ++i) {
    w.step();
    seen += static_cast<long>(w.simulation().last_step_breaks().size());
  }
  REQUIRE(w.simulation().counters().breaks > 0);
  CHECK(seen == w.simulation().counters().breaks);
  CHECK(w.ship().take_breaks().empty());
  // turned on, the log holds the breaks from then on
  w.ship().set_log_breaks(true);
  const long before = w.simulation().counters().breaks;
  for (int i = 0; i < 100; ++i) w.step();
  CHECK(static_cast<long>(w.ship().take_breaks().size()) == w.simulation().counters().breaks - before);
}

TEST_CASE("The kinematic ship body mirrors the simulation state", "[bullet]") {
  // A port turn in open water (rudders 30 deg from 8 m/s), dt = 0.05 s:
  // after each Bullet step the body's transform, motion state and velocities
  // are the state's, in float (btScalar is float in Debian's Bullet).
  Scenario sc = open_water_scenario(1.0, 0.05);
  sc.initial.u = 8.0;
  sc.initial.x = 120.0;
  sc.initial.y = -35.0;
  sc.initial.heading = 0.4;
  sc.controls.rudder = kPi / 6;
  StandaloneWorld w(sc);
  btRigidBody& body = w.ship_body();
  CHECK(body.isKinematicObject());
  auto check_mirror = [&] {
    const KinematicState& s = w.simulation().state();
    const btTransform& t = body.getWorldTransform();
    CHECK(t.getOrigin().x() == static_cast<btScalar>(s.eta.x));
    CHECK(t.getOrigin().y() == static_cast<btScalar>(s.eta.y));
    CHECK(t.getOrigin().z() == 0);
    CHECK(static_cast<double>(t.getOrigin().x()) == Approx(s.eta.x).epsilon(1e-7));
    CHECK(static_cast<double>(t.getOrigin().y()) == Approx(s.eta.y).epsilon(1e-7));
    CHECK(std::abs(wrap(yaw_of(t) - s.eta.psi)) < 1e-6);
    // no roll or pitch: the body's z axis stays vertical
    CHECK(static_cast<double>(t.getBasis().getColumn(2).z()) == Approx(1.0).epsilon(1e-6));
    btTransform m;
    body.getMotionState()->getWorldTransform(m);
    CHECK(m.getOrigin() == t.getOrigin());
    CHECK(std::abs(wrap(yaw_of(m) - s.eta.psi)) < 1e-6);
    const Vec2 v_E = s.eta.rotate_to_earth({s.nu(0), s.nu(1)});
    CHECK(static_cast<double>(body.getLinearVelocity().x()) == Approx(v_E.x()).epsilon(1e-6).margin(1e-6));
    CHECK(static_cast<double>(body.getLinearVelocity().y()) == Approx(v_E.y()).epsilon(1e-6).margin(1e-6));
    CHECK(static_cast<double>(body.getAngularVelocity().z()) == Approx(s.nu(2)).epsilon(1e-6));
  };
  check_mirror();   // at construction
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 100; ++k) w.step();
    check_mirror();
  }
  w.step_with_substeps(25, 4);
  check_mirror();
  // it turned to port by a fair angle (so the yaw check means something)
  const double turned = w.simulation().state().eta.psi - 0.4;
  INFO("turned " << turned << " rad in " << w.simulation().time() << " s");
  CHECK(turned > 0.5);
  CHECK(w.simulation().state().nu(2) > 0);
}

TEST_CASE("make_hull_shape spans the waterline from the keel to the freeboard", "[bullet]") {
  // Tor Viking-like waterline: x in [-39.5, 37.6], y in [-9, 9]; extruded
  // from z = -6.5 (draught) to +3 (freeboard).  Extreme points without
  // Bullet's collision margin (getAabb adds the margin twice: once in the
  // cached local box, once more when transforming it).
  const Hull hull = levelice::test::tor_viking_like_hull();
  const auto shape = make_hull_shape(hull, 6.5, 3.0);
  auto extreme = [&](double x, double y, double z) {
    return shape->localGetSupportingVertexWithoutMargin(
        btVector3(static_cast<btScalar>(x), static_cast<btScalar>(y), static_cast<btScalar>(z)));
  };
  CHECK(static_cast<double>(extreme(1, 0, 0).x()) == Approx(37.6).epsilon(1e-6));
  CHECK(static_cast<double>(extreme(-1, 0, 0).x()) == Approx(-39.5).epsilon(1e-6));
  CHECK(static_cast<double>(extreme(0, 1, 0).y()) == Approx(9.0).epsilon(1e-6));
  CHECK(static_cast<double>(extreme(0, -1, 0).y()) == Approx(-9.0).epsilon(1e-6));
  CHECK(static_cast<double>(extreme(0, 0, -1).z()) == Approx(-6.5).epsilon(1e-6));
  CHECK(static_cast<double>(extreme(0, 0, 1).z()) == Approx(3.0).epsilon(1e-6));
  // the stem is a point on the centreline
  CHECK(static_cast<double>(extreme(1, 0, 0).y()) == Approx(0.0).margin(1e-6));
  CHECK(shape->getNumPoints() <= 2 * static_cast<int>(hull.size()));
}

TEST_CASE("StandaloneWorld step_with_substeps runs every substep when n dt is not a float multiple", "[bullet]") {
  // Regression: step_with_substeps used to call stepSimulation(f(n dt), n,
  // f(dt)); Bullet then runs
  // int(m_localTime / f(dt)) substeps, and f(0.45) = 0.449999988 <
  // 9 f(0.05) = 0.450000006, so 0.449999988 / 0.0500000007 = 8.9999996 ->
  // 8 substeps in the first call; the missing one stays in m_localTime for
  // good (later calls are clamped to n).  10 calls x 9 substeps give 89.
  // (A probe of Bullet 3.24 over n = 1..10, 200 calls each, found exactly one
  // substep missing for dt = 1 and 2 ms with n = 5, 9, 10; 3 ms with n = 3,
  // 5, 6, 10; 7 ms with n = 3, 6, 7; 12.5, 25, 50, 100 ms with n = 9; the
  // default dt = 5 ms and dt = 10 ms were fine for every n.)
  // It now asks for (n + 1/2) dt; every (dt, n) of the probe runs n per call.
  for (double dt : {0.001, 0.002, 0.003, 0.005, 0.007, 0.01, 0.0125, 0.025, 0.05, 0.1}) {
    for (int n = 1; n <= 10; ++n) {
      const Scenario sc = open_water_scenario(1.0, dt);
      StandaloneWorld w(sc);
      w.step_with_substeps(20, n);
      INFO("dt " << dt << " n " << n << " substeps " << w.action().substeps());
      CHECK(w.action().substeps() == 20L * n);
    }
  }
}
