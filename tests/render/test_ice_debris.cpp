// The visual model of broken pieces: the hull passing a piece turns it
// against its side, presses it under and lets it go into the channel, where
// it floats back up flat.
#include "levelice/engine/bullet_world.hpp"
#include "levelice/render/ice_debris.hpp"
#include "levelice/render/scene.hpp"
#include "levelice/scenes/loader.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace levelice;
using namespace levelice::render;

namespace {
const std::string kShip = std::string(LEVELICE_SOURCE_DIR) + "/scenes/ships/tor_viking_ii.toml";

BreakEvent square_piece(const Vec2& c, double half) {
  BreakEvent b;
  b.piece_E = {c + Vec2(-half, -half), c + Vec2(half, -half), c + Vec2(half, half), c + Vec2(-half, half)};
  return b;
}

double tilt_angle(const Piece& p) { return p.tilt.angularDistance(Eigen::Quaterniond::Identity()); }
}  // namespace

TEST_CASE("a piece ahead of the bow is turned and pressed under, then floats flat behind", "[render][debris]") {
  const ShipModel ship = load_ship(kShip);
  const Hull& hull = *ship.hull;
  const double h = 0.6, freeboard = 0.6 * (1 - 880.0 / 1025.0);
  IceDebris debris(h, freeboard, ship.dims.draught);
  // 1.5 m ahead of the stem, 2 m to port; the ship runs along +x at 5 m/s
  const std::vector<BreakEvent> one = {square_piece(Vec2(hull.x_max() + 1.5, 2.0), 1.2)};
  debris.add(one);
  REQUIRE(debris.pieces().size() == 1);
  const double z_float = freeboard - h / 2;
  CHECK(debris.pieces()[0].z == Approx(z_float));
  bool touched = false, turned = false, pressed = false;
  const Twist2 nu{5.0, 0.0, 0.0};
  for (int k = 1; k <= 600; ++k) {   // 30 s
    const double t = 0.05 * k;
    const Pose2 pose{5.0 * t, 0.0, 0.0};
    debris.advance_to(t, hull, pose, nu);
    const Piece& p = debris.pieces()[0];
    if (p.in_contact) {
      touched = true;
      turned = turned || tilt_angle(p) > 0.5;
      pressed = pressed || p.z < -0.8;
      CHECK(p.z < freeboard);
    }
  }
  CHECK(touched);
  CHECK(turned);
  CHECK(pressed);
  const Piece& p = debris.pieces()[0];
  // long behind the stern: free, up, flat and in the channel (|y| < B / 2)
  CHECK(p.centre_E.x() < 5.0 * 30.0 + hull.x_min() - 20.0);
  CHECK_FALSE(p.in_contact);
  CHECK(p.z == Approx(z_float).margin(0.02));
  CHECK(tilt_angle(p) < 0.05);
  CHECK(std::abs(p.centre_E.y()) < 0.5 * ship.dims.beam);
}

TEST_CASE("the scene builder adds each break once, bare or attached (which logs them)", "[render][debris]") {
  // a bare simulation reports each step's breaks (last_step_breaks); an
  // AttachedShip also logs them all for take_breaks() (AttachOptions::
  // log_breaks): the builder reads the step's either way, the debris must be
  // the same
  Scenario sc = load_scenario(std::string(LEVELICE_SOURCE_DIR) + "/scenes/transit.toml");
  ShipSimulation bare(sc);
  StandaloneWorld world(sc);
  world.ship().set_log_breaks(true);   // (a StandaloneWorld keeps no log by default)
  SceneBuilder a(sc), b(sc);
  world.ship().set_on_step([&](const ShipSimulation& sim) { b.on_step(sim); });
  std::size_t seen = 0;
  for (int i = 0; i < 600; ++i) {   // 3 s
    bare.step();
    a.on_step(bare);
    seen += bare.last_step_breaks().size();
    world.step();
  }
  const long breaks = bare.counters().breaks;
  REQUIRE(breaks > 20);
  CHECK(seen == static_cast<std::size_t>(breaks));
  CHECK(world.simulation().counters().breaks == breaks);
  CHECK(world.ship().take_breaks().size() == static_cast<std::size_t>(breaks));
  CHECK(a.debris().pieces().size() == b.debris().pieces().size());
  CHECK(a.debris().pieces().size() <= static_cast<std::size_t>(breaks));
  CHECK(a.debris().pieces().size() + 2 >= static_cast<std::size_t>(breaks));
}
