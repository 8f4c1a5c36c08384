// Scenarios for the engine tests, built in code (tests/engine links only
// levelice_engine, not the scene loader).  The ship is the Tor Viking II of
// the paper's Table 2 (the ShipModel defaults) with the ship file's rudders
// (scenes/ships/tor_viking_ii.toml: 11.89 m^2 in total, Lambda = 1.5,
// xr = -37.6 m) and the Tor Viking-like test hull.
#pragma once

#include "levelice/engine/scenario.hpp"

#include "test_hulls.hpp"

namespace levelice::test {

/// The Tor Viking II of Table 2 with the ship file's rudders and a hull.
inline ShipModel tor_viking_ship() {
  ShipModel ship;
  ship.name = "Tor Viking II (test)";
  ship.rudder.count = 2;
  ship.rudder.area = 11.89;
  ship.rudder.aspect_ratio = 1.5;
  ship.rudder.x = -37.6;
  ship.hull = tor_viking_like_hull();
  return ship;
}

/// Open water in practice: the ShipSimulation always lays an ice sheet ahead
/// of the ship, so its edge is put 10 km ahead of the stem (no contact in
/// any of the runs here, and the displacing force's ramp stays at zero).
/// Free motion from rest at heading 0, rudders amidships, autopilot off,
/// propulsion `k`, time step `dt`.
inline Scenario open_water_scenario(double k = 1.0, double dt = 0.05) {
  Scenario s;
  s.name = "open water (test)";
  s.ship = tor_viking_ship();
  s.sheet.edge_distance = 1e4;
  s.initial = InitialState{};
  s.controls.propulsion = k;
  s.controls.rudder = 0.0;
  s.controls.autopilot = false;
  s.motion.mode = MotionSpec::Mode::free;
  s.stepper.dt = dt;
  return s;
}

/// Level ice (the defaults: 0.6 m, Table 1) with its edge `edge_distance`
/// ahead of the stem, entered at surge speed u0 and full propulsion.
inline Scenario level_ice_scenario(double u0, double dt, double edge_distance = 2.0) {
  Scenario s = open_water_scenario(1.0, dt);
  s.name = "level ice (test)";
  s.sheet.edge_distance = edge_distance;
  s.initial.u = u0;
  return s;
}

}  // namespace levelice::test
