// Ship and scene files: the shipped files give the paper's numbers in SI
// (Su, Riska & Moan 2010, Table 1-2; MODEL.md section 2), and bad input is
// refused with a message naming the file and the key (STYLE.md 6, 10).
#include "levelice/scenes/loader.hpp"

#include "levelice/engine/mmg.hpp"

#include "levelice/error.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace fs = std::filesystem;
using namespace levelice;

namespace {

constexpr double kPi = 3.14159265358979323846;

const std::string kScenes = LEVELICE_SCENES_DIR;
const std::string kShip = kScenes + "/ships/tor_viking_ii.toml";

/// A fresh folder under the system's temporary directory, removed at the end.
struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("levelice-test-scenes-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path / name;
    std::ofstream(p) << text;
    return p.string();
  }
};

/// A ship file with the struct defaults, but the main dimensions, rudder
/// position and cross-flow range of a 10 m x 10 m hull (the checks of the
/// hull against the other sections), and the given waterline rows.
std::string ship_with_waterline(const std::string& rows) {
  return "name = \"test ship\"\n[dims]\nlpp = 10.0\nbeam = 10.0\n[rudder]\nx = -4.0\n"
         "[water_forces]\nx_aft = -5.0\nx_fwd = 5.0\n[hull]\nwaterline = [" + rows + "]\n";
}

/// A scene on the shipped ship file with `body` appended.
std::string scene(const std::string& body) { return "ship = \"" + kShip + "\"\n" + body; }

/// The InputError thrown by f (fails the test if none).
template <class F>
InputError error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError thrown");
  return InputError("", "", "");
}

}  // namespace

TEST_CASE("shipped transit scene gives the paper's numbers in SI", "[scenes]") {
  const Scenario s = load_scenario(kScenes + "/transit.toml");
  CHECK(s.name == "transit");
  CHECK(s.source == kScenes + "/transit.toml");
  // paper Table 2
  const ShipModel& ship = s.ship;
  CHECK(ship.name == "Tor Viking II");
  CHECK(ship.dims.lpp == Approx(75.20));
  CHECK(ship.dims.lwl == Approx(85.02));
  CHECK(ship.dims.beam == Approx(18.0));
  CHECK(ship.dims.draught == Approx(6.5));
  CHECK(ship.water_forces.wetted_surface == Approx(1832.78));
  CHECK(ship.mass.mass == Approx(5.79e6));
  CHECK(ship.mass.inertia_zz == Approx(2.07e9));
  CHECK(ship.mass.a11 == Approx(8.79e5));
  CHECK(ship.mass.a22 == Approx(5.55e6));
  CHECK(ship.mass.a66 == Approx(1.02e9));
  CHECK(ship.mass.a26 == Approx(1.77e7));
  CHECK(ship.propulsion.diameter == Approx(4.1));
  CHECK(ship.propulsion.power == Approx(13.44e6));
  CHECK(ship.propulsion.bollard_pull == Approx(1981620.0).epsilon(1e-12));  // 202 t x 1000 x 9.81
  CHECK(ship.propulsion.open_water_speed == Approx(8.4369).margin(1e-4));   // 16.4 kn
  CHECK(ship.rudder.count == 2);
  CHECK(ship.rudder.max_angle == Approx(kPi / 4).epsilon(1e-15));
  // Decisions of the ship file
  CHECK(ship.dims.stem_angle == Approx(25.0 * kPi / 180));
  CHECK(ship.dims.entrance_angle == Approx(30.0 * kPi / 180));
  CHECK(ship.rudder.x == Approx(-37.6));
  CHECK(ship.rudder.aspect_ratio == Approx(1.5));
  CHECK(ship.water_forces.crossflow_cd == Approx(0.74));
  CHECK(ship.water_forces.x_aft == Approx(ship.hull->x_min()));
  CHECK(ship.water_forces.x_fwd == Approx(ship.hull->x_max()));
  // paper Table 1 and Section 4.4.1
  CHECK(s.ice.thickness == Approx(0.6));
  CHECK(s.ice.density == Approx(880.0));
  CHECK(s.ice.youngs_modulus == Approx(5.4e9));
  CHECK(s.ice.crushing_strength == Approx(2.3e6));
  CHECK(s.ice.flexural_strength == Approx(0.55e6));
  CHECK(s.ice.friction == Approx(0.15));
  CHECK(s.ice.bending_cf == Approx(3.1));
  CHECK(s.water.density == Approx(1025.0));
  CHECK(s.initial.u == Approx(5.5));
  CHECK(s.controls.propulsion == Approx(1.0));
  CHECK(s.sheet.edge_angle == Approx(10.0 * kPi / 180));
  CHECK(s.motion.mode == MotionSpec::Mode::free);
  CHECK(s.run.duration == Approx(300.0));
  CHECK(s.run.steady_from == Approx(100.0));
  CHECK(default_scene_path() == kScenes + "/transit.toml");
}

TEST_CASE("shipped turning and towed scenes", "[scenes]") {
  const Scenario turning = load_scenario(kScenes + "/turning.toml");
  CHECK(turning.ice.thickness == Approx(0.6));
  CHECK(turning.initial.u == Approx(5.5));
  CHECK(turning.controls.propulsion == Approx(1.0));
  CHECK(turning.controls.rudder_step_time == Approx(100.0));
  CHECK(turning.controls.rudder_step_angle == Approx(kPi / 4).epsilon(1e-15));
  CHECK(turning.run.duration == Approx(300.0));
  CHECK(turning.run.steady_from == Approx(150.0));

  const Scenario towed = load_scenario(kScenes + "/towed.toml");
  CHECK(towed.ice.thickness == Approx(0.5));
  CHECK(towed.motion.mode == MotionSpec::Mode::towed);
  CHECK(towed.motion.towed_speed == Approx(5.0));
  CHECK(towed.run.duration == Approx(60.0));
  CHECK(towed.run.steady_from == Approx(10.0));
  // keys left out keep the struct defaults
  // Cl, Cv: the ship file's [ice_calibration], which the scene does not override
  CHECK(towed.ice.radius_cl == towed.ship.ice_calibration.radius_cl);
  CHECK(towed.ice.radius_cv == towed.ship.ice_calibration.radius_cv);
  CHECK(towed.ice.bending_cf == IceProperties{}.bending_cf);
  CHECK(towed.stepper.max_iterations == StepperOptions{}.max_iterations);
}

TEST_CASE("Tor Viking II hull is symmetric with a 43 deg stem", "[scenes]") {
  const ShipModel ship = load_ship(kShip);
  REQUIRE(ship.hull.has_value());
  const Hull& hull = *ship.hull;
  const std::size_t n = hull.size();
  REQUIRE(n > 50);
  // the stem is node 0, on the centreline, with phi = atan(tan 25 deg / sin 30 deg)
  CHECK(hull.node(0).x() == 37.6);
  CHECK(hull.node(0).y() == 0.0);
  CHECK(hull.node_slope(0) * 180 / kPi == Approx(43.0).margin(0.1));
  CHECK(hull.node_slope(0) == Approx(std::atan(std::tan(25 * kPi / 180) / std::sin(30 * kPi / 180))).margin(1e-4));
  // exactly mirrored: node i and node n - i
  for (std::size_t i = 1; i < n; ++i) {
    INFO("node " << i);
    CHECK(hull.node(i).x() == hull.node(n - i).x());
    CHECK(hull.node(i).y() == -hull.node(n - i).y());
    CHECK(hull.node_slope(i) == hull.node_slope(n - i));
  }
  CHECK(hull.x_max() == Approx(37.6));
  CHECK(hull.x_min() == Approx(-39.5));
  CHECK(hull.max_beam() == Approx(18.0));
  CHECK(hull.area() > 0);  // counter-clockwise
  // rudder area: DNV minimum A = T L / 100 (1 + 25 (B/L)^2), both rudders
  const double L = 75.2, B = 18.0, T = 6.5;
  CHECK(ship.rudder.area == Approx(T * L / 100 * (1 + 25 * (B / L) * (B / L))).margin(0.01));
}

TEST_CASE("Tor Viking II's MMG hull keeps its yaw damping over the drift and yaw of a hard-over turn", "[scenes]") {
  // dN_H/dr < 0 at every drift 0-30 deg and r' = r Lpp/U in 0-1.95, to port
  // and to starboard (levelice's axes: N and r change sign together).  The
  // first estimate (N'vrr = -0.2102) failed this at beta = 30 deg,
  // r' >= 1.5: there the hull pushed the turn on, and the hard-over turn ran
  // away to beta = 28 deg, r' = 2.7 (docs/VALIDATION.md section M).
  const ShipModel ship = load_ship(kShip);
  REQUIRE(ship.mmg.has_value());
  const WaterProperties water;
  const double lpp = ship.dims.lpp, speed = 5.0, h = 1e-4;
  for (const double side : {1.0, -1.0}) {       // +1: a turn to port (r > 0, drift to starboard, v < 0)
    for (int beta_deg = 0; beta_deg <= 30; beta_deg += 5) {
      for (int i = 0; i <= 39; ++i) {
        const double beta = beta_deg * kPi / 180, r_prime = 0.05 * i;
        auto yaw_moment = [&](double rp) {
          Twist2 nu;
          nu.u = speed * std::cos(beta);
          nu.v = -side * speed * std::sin(beta);
          nu.r = side * rp * speed / lpp;
          return mmg_hull_forces(*ship.mmg, ship.dims, water, nu)(2);
        };
        const double dn_dr = (yaw_moment(r_prime + h) - yaw_moment(r_prime - h)) / (2 * h * side * speed / lpp);
        INFO("side " << side << ", beta " << beta_deg << " deg, r' " << r_prime);
        CHECK(dn_dr < 0);
      }
    }
  }
}

TEST_CASE("waterline refusals name the file and hull.waterline", "[scenes]") {
  const TempDir dir;
  struct Case {
    const char* what;
    std::string rows;
  };
  const Case cases[] = {
      {"not closed", "[0, 0, 90], [10, 0, 90], [10, 5, 90], [0, 5, 90]"},
      {"self-intersecting", "[0, 0, 90], [10, 0, 90], [10, 10, 90], [6, -3, 90], [0, 10, 90], [0, 0, 90]"},
      {"clockwise", "[0, 0, 90], [0, 5, 90], [10, 5, 90], [10, 0, 90], [0, 0, 90]"},
      {"fewer than 3 nodes", "[0, 0, 90], [10, 0, 90], [0, 0, 90]"},
      {"slope 0", "[0, 0, 90], [10, 0, 0], [10, 5, 90], [0, 5, 90], [0, 0, 90]"},
      {"slope above 90 deg", "[0, 0, 90], [10, 0, 95], [10, 5, 90], [0, 5, 90], [0, 0, 90]"},
      {"node of 2 numbers", "[0, 0, 90], [10, 0], [10, 5, 90], [0, 5, 90], [0, 0, 90]"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const std::string path = dir.write("ship.toml", ship_with_waterline(c.rows));
    const InputError e = error_of([&] { load_ship(path); });
    INFO(e.what());
    CHECK(e.where() == path);
    CHECK(std::string(e.what()).find(path) != std::string::npos);
    CHECK(std::string(e.what()).find("hull.waterline") != std::string::npos);
  }
  // and a good square is accepted, with the other values at their defaults
  const std::string good =
      dir.write("ship.toml", ship_with_waterline("[5, 0, 30], [0, 5, 90], [-5, 0, 90], [0, -5, 90], [5, 0, 30]"));
  const ShipModel ship = load_ship(good);
  CHECK(ship.hull->size() == 4);
  CHECK(ship.mass.mass == MassProperties{}.mass);
  // the slope check of the loader names the node and the degrees
  const std::string steep = dir.write("ship.toml", ship_with_waterline("[5, 0, 95], [0, 5, 90], [-5, 0, 90], [5, 0, 95]"));
  CHECK_THROWS_WITH(load_ship(steep), Catch::Contains("node 0") && Catch::Contains("(0, 90] deg") &&
                                          Catch::Contains("got 95"));
}

TEST_CASE("a ship file without a waterline is refused", "[scenes]") {
  const TempDir dir;
  const std::string path = dir.write("ship.toml", "name = \"no hull\"\n[mass]\nmass = 1e6\n");
  const InputError e = error_of([&] { load_ship(path); });
  CHECK(e.where() == path);
  CHECK(e.key() == "hull.waterline");
}

TEST_CASE("ship values out of range are reported under the file's key", "[scenes]") {
  const TempDir dir;
  const std::string hull = "\n[hull]\nwaterline = [[5, 0, 30], [0, 5, 90], [-5, 0, 90], [0, -5, 90], [5, 0, 30]]\n";
  const std::string path = dir.write("ship.toml", "[propulsion]\nbollard_pull_t = -1" + hull);
  const InputError e = error_of([&] { load_ship(path); });
  INFO(e.what());
  CHECK(e.where() == path);
  CHECK(e.key() == "propulsion.bollard_pull_t");
}

TEST_CASE("a value checked in SI is reported under the file key with its unit suffix", "[scenes]") {
  // validate() names the struct member ("rudder.max_angle", radians); the
  // error names the key as written, in a ship file and in a --set
  const TempDir dir;
  const std::string hull = "\n[hull]\nwaterline = [[5, 0, 30], [0, 5, 90], [-5, 0, 90], [0, -5, 90], [5, 0, 30]]\n";
  const InputError in_file = error_of([&] { load_ship(dir.write("ship.toml", "[rudder]\nmax_angle_deg = 95" + hull)); });
  CHECK(in_file.key() == "rudder.max_angle_deg");
  struct Case {
    std::string key, value;
  };
  for (const Case& c : {Case{"ship.rudder.max_angle_deg", "95"}, Case{"ship.propulsion.bollard_pull_t", "-1"},
                        Case{"ship.propulsion.open_water_speed_kn", "0"}, Case{"ship.dims.stem_angle_deg", "0"},
                        Case{"controls.rudder_step_deg", "60"}, Case{"ship.dims.lwl", "-1"}}) {
    Scenario s = load_scenario(default_scene_path());
    const InputError e = error_of([&] { apply_override(s, c.key, c.value); });
    INFO(c.key << "=" << c.value << " -> " << e.what());
    CHECK(e.key() == c.key);
  }
}

TEST_CASE("scene values out of range are refused naming file and key", "[scenes]") {
  const TempDir dir;
  struct Case {
    std::string body, key, text;
  };
  const Case cases[] = {
      {"[ice]\nthickness = 0\n", "ice.thickness", "got 0"},
      {"[ice]\nthickness = -0.5\n", "ice.thickness", "got -0.5"},
      {"[ice]\ncrushing_strength = -2.3e6\n", "ice.crushing_strength", "got -2300000 Pa"},
      {"[ice_sheet]\nnode_spacing = 0\n", "ice_sheet.node_spacing", "> 0 and <= 10 m (got 0 m)"},
      {"[stepper]\ndt = 0.2\n", "stepper.dt", "in [1e-06, 0.1] s (a shorter step is lost in Bullet's float time) (got 0.2 s)"},
      {"[stepper]\ndt = 1e-7\n", "stepper.dt", "(got 1e-07 s)"},
      {"[run]\nduration = 1e17\n", "run.duration", "at most 1e+09 steps of stepper.dt = 0.01 s"},
      {"[run]\nduration = 1e-9\nsteady_from = 0\n", "run.duration", "at least one and at most"},
      {"[stepper]\ntolerance = 1\n", "stepper.tolerance", "got 1"},
      {"[stepper]\nmax_iterations = 0\n", "stepper.max_iterations", "got 0"},
      {"[controls]\nrudder_deg = 50\n", "controls.rudder_deg", "within +-45 deg"},
      {"[controls]\nrudder_step_deg = -46\n", "controls.rudder_step_deg", "got -46 deg"},
      {"[controls]\nautopilot_kd = -1\n", "controls.autopilot_kd", ">= 0"},
      {"[controls]\npropulsion = 1.5\n", "controls.propulsion", "[0, 1]"},
      {"[motion]\nmode = \"towed\"\ntowed_speed = 0\n", "motion.towed_speed", "> 0 m/s"},
      {"[run]\nduration = 100\nsteady_from = 100\n", "run.steady_from", "[0, 100) s (got 100 s)"},
      {"[run]\nrecord_every = 0\n", "run.record_every", ">= 1"},
      {"[ice_sheet]\nedge_angle_deg = 90\n", "ice_sheet.edge_angle_deg", "(-90, 90) deg"},
      {"[ice]\nmin_opening_angle_deg = 0\n", "ice.min_opening_angle_deg", "deg"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.write("scene.toml", scene(c.body));
    const InputError e = error_of([&] { load_scenario(path); });
    INFO(c.body << " -> " << e.what());
    CHECK(e.where() == path);
    CHECK(e.key() == c.key);
    CHECK(e.message().find(c.text) != std::string::npos);
  }
}

TEST_CASE("unknown keys are refused with the nearest valid key", "[scenes]") {
  const TempDir dir;
  const std::string misspelt = dir.write("scene.toml", scene("[ice]\nthicknes = 0.5\n"));
  const InputError e = error_of([&] { load_scenario(misspelt); });
  CHECK(e.where() == misspelt);
  CHECK(e.key() == "ice.thicknes");
  CHECK_THAT(e.message(), Catch::Contains("unknown key") && Catch::Contains("line 3") &&
                              Catch::Contains("did you mean 'ice.thickness'?"));

  const std::string section = dir.write("scene.toml", scene("[icee]\nthickness = 0.5\n"));
  const InputError e2 = error_of([&] { load_scenario(section); });
  CHECK(e2.key() == "icee.thickness");
  CHECK_THAT(e2.message(), Catch::Contains("'ice.thickness'"));

  // ship-file keys in the ship file: the suggestion comes from the ship keys
  const std::string ship = dir.write("ship.toml", "[rudder]\nmax_angle = 45\n");
  const InputError e3 = error_of([&] { load_ship(ship); });
  CHECK(e3.where() == ship);
  CHECK(e3.key() == "rudder.max_angle");
  CHECK_THAT(e3.message(), Catch::Contains("'rudder.max_angle_deg'"));
}

TEST_CASE("wrong value types are refused naming the expected type", "[scenes]") {
  const TempDir dir;
  struct Case {
    std::string body, key, expected;
  };
  const Case cases[] = {
      {"[ice]\nthickness = \"thick\"\n", "ice.thickness", "expected a number, got a string"},
      {"[controls]\nautopilot = 1\n", "controls.autopilot", "expected a boolean"},
      {"[stepper]\nmax_iterations = 2.5\n", "stepper.max_iterations", "expected an integer"},
      {"[motion]\nmode = \"flying\"\n", "motion.mode", "expected \"free\" or \"towed\""},
      {"[ice]\nthickness = nan\n", "ice.thickness", "finite"},
      {"ice = 3\n", "ice", "expected a table"},
      {"[ice.thickness]\nx = 1\n", "ice.thickness", "expected a number, got a table"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.write("scene.toml", scene(c.body));
    const InputError e = error_of([&] { load_scenario(path); });
    INFO(c.body << " -> " << e.what());
    CHECK(e.where() == path);
    CHECK(e.key() == c.key);
    CHECK_THAT(e.message(), Catch::Contains(c.expected));
  }
}

TEST_CASE("a TOML syntax error names the file and line", "[scenes]") {
  const TempDir dir;
  const std::string path = dir.write("scene.toml", scene("[ice]\nthickness = = 0.5\n"));
  const InputError e = error_of([&] { load_scenario(path); });
  CHECK(e.where() == path);
  CHECK_THAT(e.what(), Catch::Contains(path) && Catch::Contains("syntax error") && Catch::Contains("line 3"));
}

TEST_CASE("missing scene and ship files are refused naming the path", "[scenes]") {
  const TempDir dir;
  const std::string missing_scene = (dir.path / "nope.toml").string();
  const InputError e = error_of([&] { load_scenario(missing_scene); });
  CHECK_THAT(e.what(), Catch::Contains(missing_scene) && Catch::Contains("no such file"));

  const std::string path = dir.write("scene.toml", "ship = \"ships/missing.toml\"\n");
  const InputError e2 = error_of([&] { load_scenario(path); });
  CHECK(e2.where() == path);
  CHECK(e2.key() == "ship");
  CHECK_THAT(e2.message(), Catch::Contains((dir.path / "ships/missing.toml").string()));

  const std::string no_ship = dir.write("scene.toml", "[ice]\nthickness = 0.5\n");
  const InputError e3 = error_of([&] { load_scenario(no_ship); });
  CHECK(e3.key() == "ship");
  CHECK_THAT(e3.message(), Catch::Contains("missing"));

  CHECK_THROWS_WITH(load_ship(dir.path.string()), Catch::Contains("not a regular file"));
}

TEST_CASE("the ship path is relative to the scene file", "[scenes]") {
  const TempDir dir;
  fs::create_directories(dir.path / "ships");
  dir.write("ships/box.toml",
            ship_with_waterline("[5, 0, 30], [0, 5, 90], [-5, 0, 90], [0, -5, 90], [5, 0, 30]"));
  const std::string path = dir.write("my_scene.toml", "ship = \"ships/box.toml\"\n[ice]\nthickness = 0.7\n");
  const Scenario s = load_scenario(path);
  CHECK(s.name == "my_scene");  // defaults to the file's stem
  CHECK(s.ship.name == "test ship");
  CHECK(s.ice.thickness == Approx(0.7));
  // an error inside the ship file names the ship file
  dir.write("ships/box.toml", "[mass]\nmas = 1\n");
  const InputError e = error_of([&] { load_scenario(path); });
  CHECK(e.where() == (dir.path / "ships/box.toml").string());
  CHECK(e.key() == "mass.mas");
}

TEST_CASE("apply_override sets a value with the file's conversions", "[scenes]") {
  Scenario s = load_scenario(default_scene_path());
  apply_override(s, "ice.thickness", "0.8");
  CHECK(s.ice.thickness == Approx(0.8));
  apply_override(s, "controls.rudder_deg", "-20");
  CHECK(s.controls.rudder == Approx(-20 * kPi / 180));
  apply_override(s, "motion.mode", "towed");  // a bare word is taken as a string
  CHECK(s.motion.mode == MotionSpec::Mode::towed);
  apply_override(s, "motion.mode", "\"free\"");
  CHECK(s.motion.mode == MotionSpec::Mode::free);
  apply_override(s, "controls.autopilot", "false");
  CHECK_FALSE(s.controls.autopilot);
  apply_override(s, "ship.propulsion.bollard_pull_t", "210");
  CHECK(s.ship.propulsion.bollard_pull == Approx(210 * 9810.0));
  CHECK(s.source == default_scene_path());

  apply_overrides(s, {"run.duration = 500", "run.steady_from=400"});
  CHECK(s.run.duration == Approx(500));
  CHECK(s.run.steady_from == Approx(400));
}

TEST_CASE("apply_override refuses bad keys and values and changes nothing", "[scenes]") {
  Scenario s = load_scenario(default_scene_path());
  const double h = s.ice.thickness;

  const InputError unknown = error_of([&] { apply_override(s, "ice.thicknes", "0.8"); });
  CHECK(unknown.where() == "--set");
  CHECK(unknown.key() == "ice.thicknes");
  CHECK_THAT(unknown.message(), Catch::Contains("did you mean 'ice.thickness'?"));

  const InputError range = error_of([&] { apply_override(s, "ice.thickness", "-1"); });
  CHECK(range.where() == "--set");
  CHECK(range.key() == "ice.thickness");
  CHECK(s.ice.thickness == h);
  CHECK(s.source == default_scene_path());

  const InputError type = error_of([&] { apply_override(s, "ice.thickness", "0.8m"); });
  CHECK(type.key() == "ice.thickness");
  CHECK_THAT(type.message(), Catch::Contains("expected a number"));

  const InputError rudder = error_of([&] { apply_override(s, "controls.rudder_step_deg", "60"); });
  CHECK(rudder.where() == "--set");
  CHECK(rudder.key() == "controls.rudder_step_deg");

  const InputError ship = error_of([&] { apply_override(s, "ship.rudder.area", "-3"); });
  CHECK(ship.where() == "--set");
  CHECK(ship.key() == "ship.rudder.area");

  CHECK_THROWS_AS(apply_overrides(s, {"ice.thickness"}), InputError);
  // a failing list changes nothing, even its good entries
  CHECK_THROWS_AS(apply_overrides(s, {"ice.thickness=0.9", "stepper.dt=1"}), InputError);
  CHECK(s.ice.thickness == h);
}

TEST_CASE("scenario_keys lists every scene key once", "[scenes]") {
  const std::vector<std::string> keys = scenario_keys();
  const std::set<std::string> unique(keys.begin(), keys.end());
  CHECK(unique.size() == keys.size());
  for (const char* k : {"name", "ship", "ice.thickness", "ice.min_opening_angle_deg", "ice_sheet.node_spacing",
                        "initial.heading_deg", "initial.yaw_rate_degps", "controls.autopilot_heading_deg",
                        "motion.mode", "stepper.dt", "run.record_every", "ship.rudder.area",
                        "ship.hull.waterline", "ship.propulsion.bollard_pull_t"})
    CHECK(unique.count(k) == 1);
  // every key can be set from the command line with a value of its type
  Scenario s = load_scenario(default_scene_path());
  for (const std::string& k : keys) {
    if (k == "ship" || k == "ship.hull.waterline" || k == "name" || k == "ship.name" || k == "motion.mode" ||
        k == "hydrodynamics.model")
      continue;
    INFO(k);
    const bool is_bool = k == "controls.autopilot" || k == "stepper.coriolis" || k == "stepper.locate_breaks" ||
                         k == "ice_sheet.open_water";
    const bool is_int = k.find("count") != std::string::npos || k == "stepper.max_iterations" ||
                        k == "run.record_every";
    // a value far out of range is refused with the key the user typed, or accepted
    try {
      apply_override(s, k, is_bool ? "true" : is_int ? "-7" : "-1e30");
    } catch (const InputError& e) {
      CHECK(e.where() == "--set");
      // the key typed, or its section (e.g. "ship.mass": M + A not positive definite),
      // or (a first [mmg] value on a ship without that section) the first
      // coefficient the section still misses
      const bool missing_sibling = k.rfind("ship.mmg.", 0) == 0 && e.key().rfind("ship.mmg.", 0) == 0 &&
                                   e.message().rfind("missing:", 0) == 0;
      CHECK((e.key() == k || k.compare(0, e.key().size() + 1, e.key() + ".") == 0 || missing_sibling));
    }
  }
}

TEST_CASE("apply_override can replace the ship file, relative to the working directory", "[scenes]") {
  const TempDir dir;
  const std::string box =
      dir.write("box.toml", ship_with_waterline("[5, 0, 30], [0, 5, 90], [-5, 0, 90], [0, -5, 90], [5, 0, 30]"));
  Scenario s = load_scenario(default_scene_path());
  apply_override(s, "ship", box);  // a bare path is read as a string
  CHECK(s.ship.name == "test ship");
  const InputError e = error_of([&] { apply_override(s, "ship", "\"/no/such/ship.toml\""); });
  CHECK(e.where() == "--set");
  CHECK(e.key() == "ship");
  CHECK_THAT(e.message(), Catch::Contains("/no/such/ship.toml"));
}

TEST_CASE("a ship's calibrated Cl, Cv apply unless the scene or --set says otherwise", "[scenes]") {
  const TempDir dir;
  const std::string wl = "[5, 0, 30], [0, 5, 90], [-5, 0, 90], [0, -5, 90], [5, 0, 30]";
  const std::string ship = dir.write("cal.toml", ship_with_waterline(wl) +
                                                 "[ice_calibration]\nradius_cl = 0.31\nradius_cv = -0.07\n");
  const IceProperties defaults;
  // the scene leaves Cl, Cv out: the ship's values
  Scenario s = load_scenario(dir.write("a.toml", "ship = \"" + ship + "\"\n"));
  CHECK(s.ice.radius_cl == 0.31);
  CHECK(s.ice.radius_cv == -0.07);
  // the scene sets Cl: its value for Cl, the ship's for Cv
  s = load_scenario(dir.write("b.toml", "ship = \"" + ship + "\"\n[ice]\nradius_cl = 0.2\n"));
  CHECK(s.ice.radius_cl == 0.2);
  CHECK(s.ice.radius_cv == -0.07);
  // --set of the ship's calibration applies to the run
  apply_overrides(s, {"ship.ice_calibration.radius_cl=0.4"});
  CHECK(s.ice.radius_cl == 0.4);
  // a ship without a calibration: the ice properties' defaults
  const std::string plain = dir.write("plain.toml", ship_with_waterline(wl));
  s = load_scenario(dir.write("c.toml", "ship = \"" + plain + "\"\n"));
  CHECK(s.ice.radius_cl == defaults.radius_cl);
  CHECK(s.ice.radius_cv == defaults.radius_cv);
  // out of range in the ship file: named there
  dir.write("cal.toml", ship_with_waterline(wl) + "[ice_calibration]\nradius_cv = 0.1\n");
  const InputError e = error_of([&] { load_scenario(dir.path / "a.toml"); });
  CHECK(e.where() == ship);
  CHECK(e.key() == "ice_calibration.radius_cv");
}

TEST_CASE("scenes_dir: the environment's LEVELICE_SCENES_DIR, else the source tree's scenes", "[scenes]") {
  // issue 17 case 17 (the installed fallback, share/levelice/scenes, is what
  // remains when the source tree is gone)
  const char* before = std::getenv("LEVELICE_SCENES_DIR");
  const std::string saved = before ? before : "";
  ::unsetenv("LEVELICE_SCENES_DIR");
  CHECK(scenes_dir() == kScenes);
  ::setenv("LEVELICE_SCENES_DIR", "/opt/elsewhere/scenes", 1);
  CHECK(scenes_dir() == "/opt/elsewhere/scenes");
  CHECK(default_scene_path() == "/opt/elsewhere/scenes/transit.toml");
  if (before)
    ::setenv("LEVELICE_SCENES_DIR", saved.c_str(), 1);
  else
    ::unsetenv("LEVELICE_SCENES_DIR");
}

TEST_CASE("a file that cannot be opened is refused with the system's reason", "[scenes]") {
  // hostile round 2 item 11: a symlink loop or a too-long name used to be "no such file"
  TempDir d;
  const fs::path loop = d.path / "loop.toml";
  fs::create_symlink(loop, loop);
  CHECK(error_of([&] { load_scenario(loop.string()); }).message() ==
        "cannot open '" + loop.string() + "': too many levels of symbolic links (a symbolic link loop?)");
  const std::string long_name = (d.path / (std::string(300, 'x') + ".toml")).string();
  CHECK(error_of([&] { load_scenario(long_name); }).message() ==
        "cannot open '" + long_name + "': file name too long");
  const std::string below_file = d.write("plain.toml", "x = 1\n") + "/scene.toml";
  CHECK(error_of([&] { load_scenario(below_file); }).message() ==
        "cannot open '" + below_file + "': a part of the path is not a folder");
  CHECK(error_of([&] { load_scenario((d.path / "nowhere.toml").string()); }).message() ==
        "cannot open '" + (d.path / "nowhere.toml").string() + "': no such file");
  // the ship file a scene names, the same
  const std::string sc = d.write("scene.toml", "ship = \"loop.toml\"\n");
  CHECK_THAT(error_of([&] { load_scenario(sc); }).message(), Catch::Contains("too many levels of symbolic links"));
}

TEST_CASE("an unknown key's suggestion prefers the key with its unit", "[scenes]") {
  // hostile round 2 item 14: ship.rudder.max_rate suggested ship.rudder.area
  Scenario s = load_scenario(default_scene_path());
  CHECK(error_of([&] { apply_override(s, "ship.rudder.max_rate", "5"); }).message() ==
        "unknown key; did you mean 'ship.rudder.max_rate_degps'?");
  CHECK(error_of([&] { apply_override(s, "ice_sheet.edge_angle", "5"); }).message() ==
        "unknown key; did you mean 'ice_sheet.edge_angle_deg'?");
  CHECK_THAT(error_of([&] { apply_override(s, "ice.thicknes", "0.8"); }).message(),
             Catch::Contains("did you mean 'ice.thickness'?"));
}

TEST_CASE("a 1 MB unknown key is refused at once with a bounded message", "[scenes]") {
  // hostile round 2 item 10: the edit distance of a 1 MB key to every key took minutes
  Scenario s = load_scenario(default_scene_path());
  const InputError e = error_of([&] { apply_override(s, std::string(1000000, 'q'), "1"); });
  CHECK(std::string(e.what()).size() < 500);
  CHECK_THAT(e.what(), Catch::Contains("bytes left out"));
}

TEST_CASE("a --set of an inline table sets each of its keys", "[scenes]") {
  // hostile round 2 item 14: --set 'ice={thickness=0.8}' is the same as ice.thickness=0.8
  Scenario s = load_scenario(default_scene_path());
  apply_overrides(s, {"ice={thickness=0.8, flexural_strength=600e3}"});
  CHECK(s.ice.thickness == 0.8);
  CHECK(s.ice.flexural_strength == 600e3);
  apply_overrides(s, {"ship.rudder={max_angle_deg=40}"});
  CHECK(s.ship.rudder.max_angle == Approx(40 * kPi / 180));
  CHECK_THAT(error_of([&] { apply_overrides(s, {"ice={thicknes=1}"}); }).message(),
             Catch::Contains("did you mean 'ice.thickness'?"));
  CHECK(error_of([&] { apply_overrides(s, {"ice={}"}); }).message() ==
        "an empty table sets nothing: give key=value, e.g. ice.thickness=0.8");
  // "ship" names the ship file: a table there is the wrong type, not a section
  CHECK_THAT(error_of([&] { apply_overrides(s, {"ship={x=1}"}); }).message(), Catch::Contains("expected a string"));
}

TEST_CASE("a --set message names no file line and a section given a value says it is a section", "[scenes]") {
  // hostile round 3: "(line 1)" of the one-line --set document; "ice=1" got 'did you mean name'
  Scenario s = load_scenario(default_scene_path());
  CHECK(error_of([&] { apply_override(s, "run.seed", "1.5"); }).message() ==
        "expected an integer, got a floating-point number");
  CHECK(error_of([&] { apply_override(s, "ice", "1"); }).message() ==
        "is a section, not a value: set one of its keys (ice.KEY=VALUE) or give an inline table (ice={KEY=VALUE, ...})");
  CHECK(error_of([&] { apply_override(s, "ship.rudder", "1"); }).message() ==
        "is a section, not a value: set one of its keys (ship.rudder.KEY=VALUE) or give an inline table "
        "(ship.rudder={KEY=VALUE, ...})");
}
