// Regression renders: small frames of fixed scenes at fixed times compared
// with reference PNGs (tests/render/references/, re-blessed on purpose with
// tools/bless-renders.sh), and the promises of the render pipeline: it
// never changes the simulation, and a frame at time t does not depend on the
// frame rate or the first frame.
#include "levelice/engine/run.hpp"
#include "levelice/render/frame_recorder.hpp"
#include "levelice/scenes/loader.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <algorithm>
#include <cmath>
#include <sstream>

using namespace levelice;
using namespace levelice::render;
namespace fs = std::filesystem;

namespace {

const std::string kScenes = std::string(LEVELICE_SOURCE_DIR) + "/scenes/";
const fs::path kReferences = fs::path(LEVELICE_SOURCE_DIR) / "tests/render/references";
const fs::path kOutput = fs::path(LEVELICE_BINARY_DIR) / "test-output/render";

// A reference matches when the RMSE (0-255) is at most kMaxRmse and at most
// kMaxFraction of the pixels differ by more than kLevels in some channel
// (PLATFORM.md "Regression images"): room for a Mesa update's rounding,
// none for a moved ship, a missing piece or another camera.
constexpr double kMaxRmse = 1.5;
constexpr double kMaxFraction = 0.005;
constexpr int kLevels = 8;

struct CaptureSink : FrameSink {
  std::vector<Image> images;
  void write(const Image& frame) override { images.push_back(frame); }
  void finish() override {}
  long frames() const override { return static_cast<long>(images.size()); }
};

/// Runs `sc` with levelice::run (as `levelice render` does), feeding every
/// step to `on_step`; the time series goes to `timeseries` if given.
RunResult run_with(const Scenario& sc, std::function<void(const ShipSimulation&)> on_step,
                   std::ostream* timeseries = nullptr) {
  struct Feed : RunObserver {
    std::function<void(const ShipSimulation&)> f;
    void on_step(const ShipSimulation& sim) override { f(sim); }
  } feed;
  feed.f = std::move(on_step);
  RunSettings settings;
  settings.timeseries = timeseries;
  return run(sc, settings, &feed);
}

Scenario scenario(const std::string& file, const std::vector<std::string>& sets, double duration) {
  Scenario sc = load_scenario(kScenes + file);
  apply_overrides(sc, sets);
  sc.run.duration = duration;
  sc.run.steady_from = 0;
  return sc;
}

/// Runs the scene to `t` (run_with) and returns the frame at `t` seen by each camera (w x h px).
std::vector<Image> frames_at(const Scenario& sc, double t, const std::vector<CameraKind>& cameras,
                             int w = 320, int h = 180) {
  RenderOptions ro;
  ro.width = w;
  ro.height = h;
  FrameSchedule fs;
  fs.from = t;
  fs.to = t + 1.0 / 30;
  fs.fps = 30;
  fs.dt = sc.stepper.dt;
  std::vector<CaptureSink> sinks(cameras.size());
  std::vector<std::unique_ptr<FrameRecorder>> recorders;
  for (std::size_t i = 0; i < cameras.size(); ++i)
    recorders.push_back(std::make_unique<FrameRecorder>(sc, cameras[i], ro, fs, sinks[i]));
  const RunResult out = run_with(sc, [&](const ShipSimulation& sim) {
    for (auto& r : recorders) r->on_step(sim);
  });
  REQUIRE(out.complete());
  std::vector<Image> images;
  for (const CaptureSink& s : sinks) {
    REQUIRE(s.images.size() == 1);
    images.push_back(s.images[0]);
  }
  return images;
}

std::string platform() {
  const ShipModel ship = load_ship(kScenes + "ships/tor_viking_ii.toml");
  RenderOptions ro;
  ro.width = ro.height = 32;
  ro.overlay = false;
  Renderer r(ship, ro);
  return r.gl_renderer() + "; " + r.gl_version();
}

/// The difference of `actual` from the reference `name` (no reference: +inf RMSE).
ImageDifference against_reference(const std::string& name, const Image& actual) {
  const fs::path ref = kReferences / (name + ".png");
  if (!fs::exists(ref)) {
    ImageDifference d;
    d.rmse = 1e9;
    return d;
  }
  return compare_images(actual, read_png(ref.string()), kLevels);
}

bool matches(const ImageDifference& d) {
  return d.same_size && d.rmse <= kMaxRmse && d.fraction_over <= kMaxFraction;
}

void check_reference(const std::string& name, const Image& actual) {
  const fs::path ref = kReferences / (name + ".png");
  if (std::getenv("LEVELICE_BLESS")) {
    fs::create_directories(kReferences);
    write_png(ref.string(), actual, 9);
    std::ofstream(kReferences / "PLATFORM.txt") << platform() << "\n";
    WARN("blessed " << ref.string());
    return;
  }
  if (!fs::exists(ref)) FAIL("no reference " << ref.string() << ": bless it with tools/bless-renders.sh");
  const Image expected = read_png(ref.string());
  const ImageDifference d = compare_images(actual, expected, kLevels);
  const bool ok = d.same_size && d.rmse <= kMaxRmse && d.fraction_over <= kMaxFraction;
  INFO(name << ": RMSE " << d.rmse << " (at most " << kMaxRmse << "), " << 100 * d.fraction_over
            << " % of pixels off by more than " << kLevels << " levels (at most " << 100 * kMaxFraction
            << " %), largest difference " << d.max_difference);
  if (!ok) {
    fs::create_directories(kOutput);
    const fs::path a = kOutput / (name + "-actual.png"), diff = kOutput / (name + "-diff.png");
    write_png(a.string(), actual);
    if (d.same_size) write_png(diff.string(), difference_image(actual, expected));
    std::string blessed = "(unknown)";
    if (std::ifstream in(kReferences / "PLATFORM.txt"); in) std::getline(in, blessed);
    INFO("reference " << ref.string() << "\nactual    " << a.string() << "\ndifference " << diff.string()
                      << "\nblessed on: " << blessed << "\nthis run:   " << platform()
                      << "\nif the change is intended: tools/bless-renders.sh");
    CHECK(ok);
  } else {
    CHECK(ok);
  }
}

}  // namespace

TEST_CASE("the renders use llvmpipe (pinned for the regression images)", "[render][regression]") {
  const std::string p = platform();
  INFO(p);
  CHECK(p.find("llvmpipe") != std::string::npos);
  CHECK(p.find("Core Profile") != std::string::npos);
}

TEST_CASE("regression render: transit at 8 s from the follow camera", "[render][regression]") {
  const Scenario sc = scenario("transit.toml", {}, 8.0);
  check_reference("transit_follow_8s", frames_at(sc, 8.0, {CameraKind::follow})[0]);
}

TEST_CASE("regression render: turning at 8 s (rudders over at 3 s), follow and top cameras", "[render][regression]") {
  const Scenario sc = scenario("turning.toml", {"controls.rudder_step_time=3"}, 8.0);
  const auto images = frames_at(sc, 8.0, {CameraKind::follow, CameraKind::top});
  check_reference("turning_follow_8s", images[0]);
  check_reference("turning_top_8s", images[1]);
}

namespace {

/// A deliberate breakage of a frame's scene (the regression renders must catch it).
struct Breakage {
  std::string name;
  std::function<void(RenderScene&)> edit;
};

/// One run of `sc` to `t` with one SceneBuilder; at `t` each camera's frame
/// (w x h px), first as it is, then with each breakage: images[b][camera],
/// b = 0 the real frames, b = k breakages[k - 1].
std::vector<std::vector<Image>> views_at(const Scenario& sc, double t, const std::vector<CameraKind>& cameras, int w,
                                         int h, const std::vector<Breakage>& breakages) {
  RenderOptions ro;
  ro.width = w;
  ro.height = h;
  SceneBuilder builder(sc);
  builder.set_frame_size(w, h);
  Renderer renderer(sc.ship, ro);
  const long step = std::lround(t / sc.stepper.dt);
  std::vector<std::vector<Image>> images(breakages.size() + 1);
  const RunResult out = run_with(sc, [&](const ShipSimulation& sim) {
    builder.on_step(sim);
    if (sim.counters().steps != step) return;
    for (CameraKind c : cameras)
      for (std::size_t b = 0; b <= breakages.size(); ++b) {
        RenderScene s = builder.scene(sim, c, double(w) / h);
        if (b > 0) {
          breakages[b - 1].edit(s);
          for (RenderScene& p : s.panels) breakages[b - 1].edit(p);
        }
        images[b].push_back(renderer.draw(s));
      }
  });
  REQUIRE(out.complete());
  for (const auto& v : images) REQUIRE(v.size() == cameras.size());
  return images;
}

/// Checks the real frames against their references, and that each breakage
/// makes at least one of them fail (the RMSEs are printed).
void check_late_frames(const Scenario& sc, double t, const std::vector<CameraKind>& cameras,
                       const std::vector<std::string>& names, const std::vector<Breakage>& breakages) {
  const auto images = views_at(sc, t, cameras, 640, 360, breakages);
  for (std::size_t i = 0; i < cameras.size(); ++i) check_reference(names[i], images[0][i]);
  if (std::getenv("LEVELICE_BLESS")) return;
  for (std::size_t b = 0; b < breakages.size(); ++b) {
    int failing = 0;
    std::ostringstream report;
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      const ImageDifference d = against_reference(names[i], images[b + 1][i]);
      report << "  " << names[i] << ": RMSE " << d.rmse << ", " << 100 * d.fraction_over
             << " % of pixels off by more than " << kLevels << (matches(d) ? "  (passes)" : "  (FAILS)") << "\n";
      failing += !matches(d);
    }
    WARN("breakage '" << breakages[b].name << "' (a frame fails above RMSE " << kMaxRmse << " or " << 100 * kMaxFraction
                      << " % of pixels):\n" << report.str());
    CHECK(failing >= 1);
  }
}

const Breakage kNoFloes{"no floes", [](RenderScene& s) { s.visible_pieces.clear(); }};
const Breakage kNoPressure{"pressure colouring broken (every load 0)",
                           [](RenderScene& s) { std::fill(s.line_load.begin(), s.line_load.end(), 0.0f); }};
const Breakage kFlippedHeading{"heading flipped (psi -> -psi)", [](RenderScene& s) { s.ship.psi = -s.ship.psi; }};

}  // namespace

// The late frames: the transit at 64 s (a channel full of floes behind the
// ship, a full force plot with its references), the turn at 75 s (rudders
// over at 40 s: 35 s into the turn), 640 x 360 (the plots show from 360 px).
// Each must catch real regressions: removing the floes or breaking the
// pressure colouring fails a transit frame, flipping the heading a turn
// frame (the transit's heading is 0, where a flip changes nothing).
TEST_CASE("regression render: the transit at 64 s from the follow, bow, bow-top and split cameras, and breakages fail",
          "[render][regression]") {
  check_late_frames(scenario("transit.toml", {}, 64.0), 64.0,
                    {CameraKind::follow, CameraKind::bow, CameraKind::bow_top, CameraKind::split},
                    {"transit_follow_64s", "transit_bow_64s", "transit_bowtop_64s", "transit_split_64s"},
                    {kNoFloes, kNoPressure});
}

TEST_CASE("regression render: 35 s into the turn from the top and track cameras, and a flipped heading fails",
          "[render][regression]") {
  check_late_frames(scenario("turning.toml", {"controls.rudder_step_time=40"}, 75.0), 75.0,
                    {CameraKind::top, CameraKind::track}, {"turning_top_75s", "turning_track_75s"},
                    {kFlippedHeading, kNoFloes});
}

// Occlusion culling (RenderOptions::cull_hidden) only leaves out what the
// ship hides: the same pixels, multisampled, from the cameras fixed to the
// ship, in the transit (floes behind the hull) and in the turn.
TEST_CASE("leaving out what the ship hides does not change the picture", "[render][regression][cull]") {
  struct Case {
    Scenario sc;
    double t;
  };
  const std::vector<Case> cases = {{scenario("transit.toml", {}, 64.1), 64.0},
                                   {scenario("turning.toml", {"controls.rudder_step_time=40"}, 75.1), 75.0}};
  const std::vector<CameraKind> cameras = {CameraKind::bow, CameraKind::bow_top, CameraKind::split};
  for (const Case& c : cases) {
    FrameSchedule fs;
    fs.from = c.t;
    fs.to = c.t + 0.1;   // 3 frames: the map of what the ship hides is made at the second
    fs.fps = 30;
    fs.dt = c.sc.stepper.dt;
    std::vector<CaptureSink> sinks(2 * cameras.size());
    std::vector<std::unique_ptr<FrameRecorder>> recorders;
    for (std::size_t i = 0; i < sinks.size(); ++i) {
      RenderOptions ro;
      ro.width = 640;
      ro.height = 360;
      ro.samples = 4;
      ro.cull_hidden = i % 2 == 1;
      recorders.push_back(std::make_unique<FrameRecorder>(c.sc, cameras[i / 2], ro, fs, sinks[i]));
    }
    REQUIRE(run_with(c.sc, [&](const ShipSimulation& sim) {
              for (auto& r : recorders) r->on_step(sim);
            }).complete());
    for (std::size_t k = 0; k < cameras.size(); ++k) {
      const CaptureSink &all = sinks[2 * k], &culled = sinks[2 * k + 1];
      INFO(c.sc.name << ", camera " << camera_name(cameras[k]));
      REQUIRE(all.images.size() == 3);
      REQUIRE(culled.images.size() == 3);
      for (std::size_t f = 0; f < 3; ++f) CHECK(all.images[f].rgba == culled.images[f].rgba);
      // it did leave something out
      CHECK(recorders[2 * k + 1]->renderer().last_triangles() < recorders[2 * k]->renderer().last_triangles());
    }
  }
}

TEST_CASE("a frame at time t is the same whatever the frame rate and the first frame", "[render][frames]") {
  const Scenario sc = scenario("transit.toml", {}, 3.0);
  // 10 fps from 0 s: frame 30 is at 3.0 s; 30 fps from 2.9 s: frame 3
  RenderOptions ro;
  ro.width = 160;
  ro.height = 90;
  CaptureSink a, b;
  FrameRecorder ra(sc, CameraKind::follow, ro, FrameSchedule{0.0, 3.05, 10, sc.stepper.dt}, a);
  FrameRecorder rb(sc, CameraKind::follow, ro, FrameSchedule{2.9, 3.0 + 1.0 / 60, 30, sc.stepper.dt}, b);
  REQUIRE(run_with(sc, [&](const ShipSimulation& sim) {
            ra.on_step(sim);
            rb.on_step(sim);
          }).complete());
  REQUIRE(a.images.size() == 31);
  REQUIRE(b.images.size() == 4);
  CHECK(a.images[30].rgba == b.images[3].rgba);
  CHECK(a.images[29].rgba != a.images[30].rgba);   // and the picture does move
}

TEST_CASE("frames are taken at the video's rate from simulated time", "[render][frames]") {
  const FrameSchedule s{1.0, 2.0, 30, 0.005};
  CHECK(s.count() == 30);
  CHECK(s.step_of(0) == 200);
  CHECK(s.step_of(1) == 207);     // 1.0333 s -> step 206.67 -> 207
  CHECK(s.step_of(29) == 393);
  CHECK(FrameSchedule{0.0, 300.0, 30, 0.005}.count() == 9000);
  CHECK(FrameSchedule{0.0, 1.0, 30, 0.005}.step_of(0) == 1);   // t = 0: the first step
}

TEST_CASE("rendering does not change the simulation: same time series with and without", "[render][determinism]") {
  // uniform ice, and varying ice (the views then read the thickness field for the sheet's shading)
  const bool varying = GENERATE(false, true);
  INFO((varying ? "varying ice (thickness CoV 0.3)" : "uniform ice"));
  const Scenario sc = varying ? scenario("turning.toml", {"controls.rudder_step_time=1", "ice.thickness_cov=0.3"}, 3.0)
                              : scenario("turning.toml", {"controls.rudder_step_time=1"}, 3.0);
  REQUIRE(sc.ice.variability.thickness.cov == (varying ? 0.3 : 0.0));
  std::ostringstream plain, rendered;
  REQUIRE(run_with(sc, [](const ShipSimulation&) {}, &plain).complete());
  RenderOptions ro;
  ro.width = 160;
  ro.height = 90;
  CaptureSink sink;
  // the split camera reads everything the others do (bow, bow-top, plots, contacts, loads, breaks)
  FrameRecorder rec(sc, CameraKind::split, ro, FrameSchedule{0.0, 3.0, 10, sc.stepper.dt}, sink);
  CaptureSink track_sink;
  FrameRecorder track(sc, CameraKind::track, ro, FrameSchedule{0.0, 3.0, 10, sc.stepper.dt}, track_sink);
  REQUIRE(run_with(sc, [&](const ShipSimulation& sim) {
            rec.on_step(sim);
            track.on_step(sim);
          }, &rendered).complete());
  CHECK(sink.images.size() == 30);
  CHECK(track_sink.images.size() == 30);
  const std::string ta = plain.str(), tb = rendered.str();
  CHECK(ta.size() > 50000);
  CHECK(ta == tb);
  CHECK(rec.builder().debris().pieces().size() > 10);   // it did see the breaks
}

TEST_CASE("other bodies added by the decorate hook are drawn where their pose puts them", "[render][solids]") {
  // top view of the transit at 2 s, once as it is and once with a 20 x 20 x 4 m
  // green box 40 m to port of the ship: only the box's pixels change, and
  // there are about as many green ones as its top face covers
  // (130 m of water top to bottom over 180 px: 0.72 m per pixel)
  const Scenario sc = scenario("transit.toml", {}, 2.0);
  RenderOptions ro;
  ro.width = 320;
  ro.height = 180;
  ro.overlay = false;
  Mesh box;
  box.add_box({-10, -10, -2}, {10, 10, 2}, Rgba{0, 230, 0, 255});
  std::vector<Image> got;
  for (int with_box = 0; with_box < 2; ++with_box) {
    CaptureSink sink;
    FrameRecorder rec(sc, CameraKind::top, ro, FrameSchedule{2.0, 2.0 + 1.0 / 30, 30, sc.stepper.dt}, sink);
    if (with_box)
      rec.set_decorate([&](RenderScene& s) {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.translation() = Eigen::Vector3d(s.ship.x, s.ship.y + 40, 0);
        s.solids.push_back({&box, pose});
      });
    REQUIRE(run_with(sc, [&](const ShipSimulation& sim) { rec.on_step(sim); }).complete());
    REQUIRE(sink.images.size() == 1);
    got.push_back(sink.images[0]);
  }
  long green = 0, changed = 0;
  for (int y = 0; y < ro.height; ++y)
    for (int x = 0; x < ro.width; ++x) {
      const std::uint8_t* a = got[0].pixel(x, y);
      const std::uint8_t* b = got[1].pixel(x, y);
      if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2]) ++changed;
      if (b[1] > b[0] + 60 && b[1] > b[2] + 60) ++green;
    }
  const double expected = (20.0 / 0.722) * (20.0 / 0.722);   // about 770 px
  CHECK(green == Approx(expected).epsilon(0.2));
  CHECK(changed == Approx(expected).epsilon(0.3));
}
