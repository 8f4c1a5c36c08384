// The scene built from a simulation (render/scene.hpp): the ship at its
// pose, the follow and top cameras placed by hand, the intact ice's
// half-plane and freeboard, the channel cut into it, the track, the camera
// heading's first-order lag, and the overlay's numbers (the plot's means of
// the surge ice force over each visual step, the speed in knots, the
// heading in [0, 360) degrees).
#include "levelice/error.hpp"
#include "levelice/render/scene.hpp"
#include "levelice/render/text.hpp"
#include "levelice/scenes/loader.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

using namespace levelice;
using namespace levelice::render;

namespace {

constexpr double kPi = std::numbers::pi;
double deg(double d) { return d * kPi / 180.0; }

Scenario transit() { return load_scenario(std::string(LEVELICE_SOURCE_DIR) + "/scenes/transit.toml"); }

/// The transit off the origin, at heading 30 deg (the autopilot holding it).
Scenario turned_transit() {
  Scenario sc = transit();
  sc.initial.x = 100.0;
  sc.initial.y = -50.0;
  sc.initial.heading = deg(30);
  sc.controls.autopilot_heading = deg(30);
  return sc;
}

/// The camera heading of a follow view: target - eye = R(psi) (113, 28)
/// (18 m ahead of the ship, 95 m behind and 28 m to starboard of it).
double follow_heading(const Camera& c) {
  return std::atan2(c.target.y() - c.eye.y(), c.target.x() - c.eye.x()) - std::atan2(28.0, 113.0);
}

}  // namespace

TEST_CASE("camera names parse both ways and a wrong one is refused naming it", "[render][scene]") {
  CHECK(parse_camera("follow", "cli", "--camera") == CameraKind::follow);
  CHECK(parse_camera("top", "cli", "--camera") == CameraKind::top);
  CHECK(std::string(camera_name(CameraKind::follow)) == "follow");
  CHECK(std::string(camera_name(CameraKind::top)) == "top");
  for (const char* name : {"bow", "bow-top", "track", "split"})
    CHECK(std::string(camera_name(parse_camera(name, "cli", "--camera"))) == name);
  CHECK_THROWS_WITH(parse_camera("side", "cli", "--camera"), Catch::Contains("side") && Catch::Contains("follow"));
  CHECK_THROWS_AS(parse_camera("Top", "cli", "--camera"), InputError);
}

TEST_CASE("the follow camera: 95 m behind, 28 m to starboard, 38 m up, looking 18 m ahead of the ship",
          "[render][scene][camera]") {
  const Scenario sc = turned_transit();
  const ShipSimulation sim(sc);
  const SceneBuilder b(sc);
  const RenderScene s = b.scene(sim, CameraKind::follow, 16.0 / 9.0);
  // the ship where the simulation has it, and the renderer's origin there
  CHECK(s.ship.x == 100.0);
  CHECK(s.ship.y == -50.0);
  CHECK(s.ship.psi == deg(30));
  CHECK(s.origin_E == Vec2(100.0, -50.0));
  CHECK(s.time == 0.0);
  // dir = (cos 30, sin 30) = (0.8660254, 0.5), starboard = (0.5, -0.8660254):
  // eye = (100, -50) - 95 dir + 28 starboard = (100 - 82.2724134 + 14, -50 - 47.5 - 24.2487113)
  //     = (31.7275866, -121.7487113)
  // target = (100, -50) + 18 dir = (115.5884573, -41)
  const Camera& c = s.camera;
  CHECK_FALSE(c.orthographic);
  CHECK(c.eye.x() == Approx(31.7275866).epsilon(1e-8));
  CHECK(c.eye.y() == Approx(-121.7487113).epsilon(1e-8));
  CHECK(c.eye.z() == 38.0);
  CHECK(c.target.x() == Approx(115.5884573).epsilon(1e-9));
  CHECK(c.target.y() == Approx(-41.0).epsilon(1e-9));
  CHECK(c.target.z() == 0.0);
  CHECK(c.up == Eigen::Vector3d::UnitZ());
  CHECK(c.fov_y == Approx(deg(40)).epsilon(1e-12));
  // 40 m ahead of the ship is where detail is kept
  CHECK(s.focus_E.x() == Approx(100 + 40 * std::cos(deg(30))).epsilon(1e-12));
  CHECK(s.focus_E.y() == Approx(-50 + 40 * std::sin(deg(30))).epsilon(1e-12));
  CHECK(follow_heading(c) == Approx(deg(30)).epsilon(1e-12));
}

TEST_CASE("the top camera: orthographic, north up, over a point 12 m ahead of the ship", "[render][scene][camera]") {
  const Scenario sc = turned_transit();
  const ShipSimulation sim(sc);
  const SceneBuilder b(sc);
  const RenderScene s = b.scene(sim, CameraKind::top, 16.0 / 9.0);
  const Camera& c = s.camera;
  CHECK(c.orthographic);
  CHECK(c.ortho_height == 130.0);
  // (100, -50) + 12 (cos 30, sin 30) = (110.3923048, -44)
  CHECK(c.eye.x() == Approx(110.3923048).epsilon(1e-9));
  CHECK(c.eye.y() == Approx(-44.0).epsilon(1e-9));
  CHECK(c.eye.z() == 400.0);
  CHECK(c.target.x() == c.eye.x());
  CHECK(c.target.y() == c.eye.y());
  CHECK(c.target.z() == 0.0);
  CHECK(c.up == Eigen::Vector3d::UnitY());
  CHECK(s.focus_E.x() == Approx(110.3923048).epsilon(1e-9));
  // the half-diagonal of a 130 m x 231.1 m view plus 10 m:
  // 65 sqrt(1 + (16/9)^2) + 10 = 65 sqrt(4.1604938) + 10 = 65 x 2.0397289 + 10 = 142.5823760
  CHECK(s.view_radius == Approx(142.5823760).epsilon(1e-9));
}

TEST_CASE("the ice of the scene: the half-plane ahead of the initial edge, at its freeboard", "[render][scene][ice]") {
  const Scenario sc = turned_transit();
  const ShipSimulation sim(sc);
  const SceneBuilder b(sc);
  const RenderScene s = b.scene(sim, CameraKind::follow, 16.0 / 9.0);
  REQUIRE(s.has_ice);
  // freeboard h (1 - rho_i/rho_w) = 0.6 (1 - 880/1025) = 0.0848780 m, bottom 0.6 m below it
  CHECK(s.ice_top_z == Approx(0.0848780488).epsilon(1e-9));
  CHECK(s.ice_bottom_z == Approx(0.0848780488 - 0.6).epsilon(1e-9));
  // the ice lies towards heading + edge angle = 40 deg, the edge along it at -50 deg
  CHECK(s.sheet_into.x() == Approx(std::cos(deg(40))).margin(1e-12));
  CHECK(s.sheet_into.y() == Approx(std::sin(deg(40))).margin(1e-12));
  CHECK(s.sheet_along.x() == Approx(std::cos(deg(-50))).margin(1e-12));
  CHECK(s.sheet_along.y() == Approx(std::sin(deg(-50))).margin(1e-12));
  const IceEdge& e = sim.ice()->edge();
  CHECK(s.sheet_point_E == e.position(e.head()));
  // the stem is 2 m from the edge along the track: 2 cos 10 deg from the line
  const Vec2 stem = s.ship.to_earth(Vec2(sim.hull().x_max(), 0.0));
  CHECK((s.sheet_point_E - stem).dot(s.sheet_into) == Approx(2.0 * std::cos(deg(10))).epsilon(1e-9));
  // nothing cut yet: the edge is the straight line, no channel
  CHECK(s.channel.empty());
  REQUIRE(s.edge.size() >= 2);
  CHECK(s.edge.front() == e.position(e.head()));
  CHECK(s.edge.back() == e.position(e.tail()));
  for (const Vec2& p : s.edge) CHECK(std::abs(cross(s.sheet_along, p - s.sheet_point_E)) < 1e-6);
  // the track: the ship's origin, then its stem
  REQUIRE(s.track.size() == 2);
  CHECK(s.track[0] == s.ship.position());
  CHECK((s.track[1] - stem).norm() < 1e-12);
}

TEST_CASE("after 3 s of transit the scene's channel is cut into the ice and its overlay tells the state",
          "[render][scene][ice][overlay]") {
  Scenario sc = transit();
  ShipSimulation sim(sc);
  SceneBuilder b(sc);
  // the surge ice force of every step, to average by hand over each 0.05 s visual step
  std::vector<double> step_force;   // kN, -F1_ice of the step ending at (k + 1) dt
  const auto steps = static_cast<std::size_t>(std::lround(3.0 / sc.stepper.dt));
  const auto per_visual = static_cast<std::size_t>(std::lround(0.05 / sc.stepper.dt));   // steps per 0.05 s
  const auto per_second = static_cast<std::size_t>(std::lround(1.0 / sc.stepper.dt));
  REQUIRE(per_visual >= 1);
  for (std::size_t k = 0; k < steps; ++k) {
    sim.step();
    b.on_step(sim);
    step_force.push_back(-sim.forces().ice()(0) / 1e3);
  }
  REQUIRE(sim.time() == Approx(3.0).epsilon(1e-12));
  REQUIRE(sim.counters().breaks > 10);
  const RenderScene s = b.scene(sim, CameraKind::top, 16.0 / 9.0);
  CHECK(s.ship.x == sim.state().eta.x);
  CHECK(s.ship.psi == sim.state().eta.psi);
  CHECK(s.time == sim.time());

  // the channel: runs from the initial line into the ice and back to it
  REQUIRE(s.channel.size() >= 3);
  auto off_line = [&](const Vec2& p) { return cross(s.sheet_along, p - s.sheet_point_E); };
  CHECK(std::abs(off_line(s.channel.front())) < 1e-6);
  CHECK(std::abs(off_line(s.channel.back())) < 1e-6);
  std::size_t into_ice = 0;
  for (std::size_t i = 1; i + 1 < s.channel.size(); ++i) {
    CHECK((s.channel[i] - s.sheet_point_E).dot(s.sheet_into) > -1e-6);   // never on the water side
    into_ice += std::abs(off_line(s.channel[i])) > 1e-6;
  }
  CHECK(into_ice + 2 >= s.channel.size() / 2);
  // cut by the bow: its deepest point reaches to the bow's shoulders at least
  double deepest = 0;
  for (const Vec2& p : s.channel) deepest = std::max(deepest, (p - s.sheet_point_E).dot(s.sheet_into));
  const Vec2 stem = s.ship.to_earth(Vec2(sim.hull().x_max(), 0.0));
  const double stem_depth = (stem - s.sheet_point_E).dot(s.sheet_into);
  INFO("channel " << deepest << " m into the ice, the stem " << stem_depth << " m");
  CHECK(stem_depth > 10.0);
  CHECK(deepest >= stem_depth - 2.0);

  // the track: points 2 m apart (5.5 m/s: a point every visual step or so), then the ship and its stem
  REQUIRE(s.track.size() >= 5);
  for (std::size_t i = 0; i + 3 < s.track.size(); ++i) CHECK((s.track[i + 1] - s.track[i]).norm() >= 2.0);
  CHECK(s.track[s.track.size() - 2] == s.ship.position());
  CHECK((s.track.back() - stem).norm() < 1e-12);

  // the force plot: one sample per 0.05 s visual step, the mean of its steps
  REQUIRE(!s.plots.empty());
  const PlotSeries& plot = s.plots[0];
  REQUIRE(plot.samples.size() == 60);
  for (std::size_t k = 0; k < plot.samples.size(); ++k) {
    double mean = 0;
    for (std::size_t j = per_visual * k; j < per_visual * (k + 1); ++j) mean += step_force[j];
    mean /= static_cast<double>(per_visual);
    INFO("visual step " << k);
    CHECK(plot.samples[k].x() == Approx(0.05 * static_cast<double>(k + 1)).epsilon(1e-12));
    CHECK(plot.samples[k].y() == Approx(mean).epsilon(1e-9).margin(1e-9));
  }
  CHECK(s.plot_span == 60.0);
  CHECK(plot.title == "surge ice force, kN");
  // a fixed axis (2.2 x the larger reference, in whole 500 kN), the scene's references
  CHECK(plot.vmin == 0);
  CHECK(plot.vmax == 2000);
  REQUIRE(plot.references.size() == 2);
  CHECK(plot.references[0].value == Approx(881));
  CHECK(plot.references[0].label == "paper 881");
  CHECK(plot.references[1].value == Approx(825));
  CHECK(plot.references[1].label == "trials 825");
  CHECK(plot.mean_window == 10.0);
  CHECK(s.plots.size() == 1);   // speed and yaw rate only with SceneOptions::traces

  // the overlay: name and time, speed in knots and heading, the 1 s mean ice force, rudder and breaks
  REQUIRE(s.lines.size() == 5);
  const std::string fsp = "\xe2\x80\x87";   // figure space: the numbers keep their width
  CHECK(s.lines[0] == "transit    t = " + fsp + fsp + "3.0 s");
  const double kn = sim.state().nu.head<2>().norm() * 3600 / 1852;
  char speed[32];
  std::snprintf(speed, sizeof speed, "speed %.1f kn", kn);
  CHECK(s.lines[1].rfind(speed, 0) == 0);
  double last_second = 0;
  for (std::size_t j = steps - per_second; j < steps; ++j) last_second += step_force[j];
  last_second /= static_cast<double>(per_second);
  INFO(s.lines[2] << " against a 1 s mean of " << last_second << " kN");
  std::string force = s.lines[2].substr(std::string("surge ice force ").size());
  while (force.rfind(fsp, 0) == 0) force = force.substr(fsp.size());
  const double shown = std::stod(force);
  CHECK(shown == Approx(last_second).epsilon(0.05));
  CHECK(s.lines[2].find("kN  (1 s mean)") != std::string::npos);
  CHECK(s.lines[3].rfind("rudder ", 0) == 0);
  CHECK(s.lines[3].find(std::to_string(sim.counters().breaks) + " breaks") != std::string::npos);
  CHECK(s.lines[4] == "ice h 0.60 m   \xcf\x83" "f 0.55 MPa   \xcf\x83" "c 2.3 MPa");
}

TEST_CASE("the heading shown is the compass heading, clockwise from north, with psi beside it", "[render][scene][overlay]") {
  // E: x east, y north, psi anticlockwise from x: the compass heading is 90 deg - psi,
  // so it falls in a port turn (psi grows)
  for (const auto& [psi, shown] : {std::pair<double, std::string>{-10.0, "100"}, {0.0, "090"}, {30.0, "060"},
                                   {90.0, "000"}, {359.6, "090"}, {370.0, "080"}, {-370.0, "100"}, {180.0, "270"}}) {
    Scenario sc = transit();
    sc.initial.heading = deg(psi);
    sc.controls.autopilot_heading = deg(psi);
    const ShipSimulation sim(sc);
    const SceneBuilder b(sc);
    const RenderScene s = b.scene(sim, CameraKind::top, 1.0);
    INFO(psi << " deg: " << s.lines[1]);
    CHECK(s.lines[1].rfind("speed 10.7 kn    heading " + shown + "\xc2\xb0  (\xcf\x88 ", 0) == 0);   // 5.5 m/s = 10.69 kn
  }
}

TEST_CASE("overlay numbers keep their width: the text panel does not change width with the digits", "[render][scene][overlay]") {
  Scenario sc = transit();
  const ShipSimulation sim(sc);
  const SceneBuilder b(sc);
  const RenderScene s = b.scene(sim, CameraKind::follow, 1.0);
  const FontAtlas font(default_font_path(), 20);
  // digits and figure spaces all advance as far as '0' in the overlay; the
  // font's own digits are tabular too
  for (char c = '1'; c <= '9'; ++c) CHECK(font.glyph(static_cast<char32_t>(c)).advance == font.glyph(U'0').advance);
  CHECK(font.glyph(U'\u2007').advance == font.glyph(U'0').advance);
  CHECK(font.glyph(U'\u03c8').advance != font.glyph(U'?').advance);   // psi is in the atlas
  // t = 0.0 s is padded to the width of 300.0 s
  CHECK(s.lines[0].find("t = \xe2\x80\x87\xe2\x80\x87" "0.0 s") != std::string::npos);
}

TEST_CASE("the follow camera's heading lags the ship's with a 3 s time constant", "[render][scene][camera]") {
  // open water (the edge 10 km ahead), rudders 35 deg to port from the start:
  // the camera heading follows c += (1 - exp(-0.05/3)) wrap(psi - c) at
  // every 0.05 s visual step, starting at the first step's heading
  Scenario sc = transit();
  sc.sheet.edge_distance = 1e4;
  sc.controls.autopilot = false;
  sc.controls.rudder_step_time = 0.0;
  sc.controls.rudder_step_angle = deg(35);
  sc.stepper.dt = 0.01;
  ShipSimulation sim(sc);
  SceneBuilder b(sc);
  const double a = 1 - std::exp(-0.05 / 3.0);
  double cam = 0;
  bool started = false;
  int visual = 0;
  for (int k = 0; k < 2000; ++k) {   // 20 s
    sim.step();
    b.on_step(sim);
    if (sim.time() + 1e-9 >= 0.05 * (visual + 1)) {
      ++visual;
      cam = started ? cam + a * std::remainder(sim.state().eta.psi - cam, 2 * kPi) : sim.state().eta.psi;
      started = true;
    }
  }
  const double psi = sim.state().eta.psi;
  const double r = sim.state().nu(2);
  const RenderScene s = b.scene(sim, CameraKind::follow, 16.0 / 9.0);
  const double shown = follow_heading(s.camera);
  INFO("ship heading " << psi << " rad, camera " << shown << " rad, yaw rate " << r << " rad/s");
  REQUIRE(r > 0.005);        // turning to port
  CHECK(psi > deg(30));
  CHECK(shown == Approx(cam).margin(1e-9));
  CHECK(shown < psi);        // behind the turn
  CHECK(shown > psi - deg(30));
  // a first-order lag of a ramp trails it by about r tau once settled
  CHECK(psi - shown == Approx(r * 3.0).epsilon(0.35));
  // the top camera turns with the ship at once (north up, centre ahead of the ship)
  const RenderScene t = b.scene(sim, CameraKind::top, 16.0 / 9.0);
  CHECK(t.camera.eye.x() == Approx(s.ship.x + 12 * std::cos(psi)).epsilon(1e-12));
  CHECK(t.camera.eye.y() == Approx(s.ship.y + 12 * std::sin(psi)).epsilon(1e-12));
}

TEST_CASE("varying ice: the sheet is shaded by the realised thickness factor over the view, uniform ice not at all",
          "[render][scene][ice]") {
  Scenario sc = transit();
  sc.ice.variability.thickness.cov = 0.3;
  sc.run.seed = 7;
  ShipSimulation sim(sc);
  SceneBuilder b(sc);
  for (int k = 0; k < 200; ++k) {   // 1 s
    sim.step();
    b.on_step(sim);
  }
  const RenderScene s = b.scene(sim, CameraKind::top, 16.0 / 9.0);
  REQUIRE(s.thickness_n == 49);
  REQUIRE(s.thickness_factor.size() == 49u * 49u);
  const IceConditions& cond = sim.ice()->model().conditions;
  REQUIRE_FALSE(cond.uniform());
  // the grid covers the view (at most 600 m) around its focus
  CHECK(s.thickness_cell_m * 48 == Approx(std::min(2 * s.view_radius, 600.0)));
  CHECK((s.thickness_origin_E + 24 * s.thickness_cell_m * Vec2(1, 1) - s.focus_E).norm() < 1e-9);
  float lo = 1e9f, hi = 0;
  for (int y = 0; y < 49; y += 6)
    for (int x = 0; x < 49; x += 8) {
      const double f = cond.thickness_factor(s.thickness_origin_E + s.thickness_cell_m * Vec2(double(x), double(y)));
      CHECK(s.thickness_factor[static_cast<std::size_t>(y * 49 + x)] == Approx(f).epsilon(1e-6));
    }
  for (float f : s.thickness_factor) {
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  INFO("thickness factor over the view " << lo << " .. " << hi);
  CHECK(lo < 0.85f);   // CoV 0.3 over about 3.5 correlation lengths: it varies
  CHECK(hi > 1.15f);
  bool cov_shown = false;
  for (const std::string& line : s.lines) cov_shown = cov_shown || line.find("h CoV 0.30") != std::string::npos;
  CHECK(cov_shown);

  Scenario plain = transit();
  ShipSimulation sim0(plain);
  SceneBuilder b0(plain);
  sim0.step();
  b0.on_step(sim0);
  const RenderScene u = b0.scene(sim0, CameraKind::top, 16.0 / 9.0);
  CHECK(u.thickness_n == 0);
  CHECK(u.thickness_factor.empty());
}

TEST_CASE("the track camera: north up, the track, the ship and the fitted circle in the frame, clear of the plot",
          "[render][scene][camera]") {
  Scenario sc = load_scenario(std::string(LEVELICE_SOURCE_DIR) + "/scenes/turning.toml");
  sc.controls.rudder_step_time = 5.0;
  ShipSimulation sim(sc);
  SceneBuilder b(sc);
  b.set_frame_size(1280, 720);
  for (int k = 0; k < 8000; ++k) {   // 40 s: 35 s into the turn
    sim.step();
    b.on_step(sim);
  }
  const double aspect = 16.0 / 9.0;
  const RenderScene s = b.scene(sim, CameraKind::track, aspect);
  REQUIRE(s.camera.orthographic);
  CHECK(s.camera.up == Eigen::Vector3d::UnitY());
  const double H = s.camera.ortho_height, W = H * aspect;
  CHECK(std::fmod(H, 100.0) == 0.0);
  const double x0 = s.camera.eye.x() - 0.5 * W, y0 = s.camera.eye.y() - 0.5 * H;
  // inside the frame, above its bottom 28 % (the force plot and the scale bar)
  auto clear = [&](const Vec2& p) { return p.x() > x0 && p.x() < x0 + W && p.y() > y0 + 0.28 * H && p.y() < y0 + H; };
  REQUIRE(s.track_line.size() > 20);
  for (const Vec2& p : s.track_line) CHECK(clear(p));
  CHECK(clear(s.ship.position()));
  REQUIRE(s.circle_ok);
  INFO("circle radius " << s.circle_radius << " m, window " << H << " m high");
  CHECK(s.circle_radius > 100.0);
  CHECK(s.circle_radius < 2000.0);
  for (const Vec2& d : {Vec2(1, 0), Vec2(-1, 0), Vec2(0, 1), Vec2(0, -1)})
    CHECK(clear(s.circle_centre_E + 0.999 * s.circle_radius * d));
}
