// The renderer's CPU cost per frame, without the simulation or the encoder:
// runs a scene to time T (feeding the scene builder every step, as
// `levelice render` does), then draws the frame at T N times and reports the
// process's CPU time (all threads: llvmpipe's rasterizer threads too) per
// draw.  On a shared machine CPU time is steadier than wall time.
//   usage: render-frame-bench SCENE CAMERA [T=60] [N=100] [WxH=1280x720] [MSAA=4] [CULL=1]
//   RENDER_FRAME_BENCH_PNG=file.png also writes the (last) frame; RFB_PIECES=A,B keeps only
//   the pieces A to B m from the eye (what the pieces at some distance cost).
#include "levelice/engine/run.hpp"
#include "levelice/render/image.hpp"
#include "levelice/render/renderer.hpp"
#include "levelice/render/scene.hpp"
#include "levelice/scenes/loader.hpp"

#include <sys/resource.h>
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>   // instruction counts of the draws only:
#else                             //   LP_NUM_THREADS=0 valgrind --tool=callgrind --instr-atstart=no ...
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

using namespace levelice;
using namespace levelice::render;

namespace {
double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

int main(int argc, char** argv) try {
  if (argc < 3) {
    std::fprintf(stderr, "usage: render-frame-bench SCENE CAMERA [T=60] [N=100] [WxH=1280x720] [MSAA=4] [CULL=1]\n");
    return 2;
  }
  const double t = argc > 3 ? std::atof(argv[3]) : 60.0;
  const int n = argc > 4 ? std::atoi(argv[4]) : 100;
  int w = 1280, h = 720;
  if (argc > 5) std::sscanf(argv[5], "%dx%d", &w, &h);
  Scenario sc = load_scenario(argv[1]);
  sc.run.duration = t;
  sc.run.steady_from = 0;
  const CameraKind camera = parse_camera(argv[2], "render-frame-bench", "CAMERA");
  RenderOptions ro;
  ro.width = w;
  ro.height = h;
  ro.samples = argc > 6 ? std::atoi(argv[6]) : 4;
  ro.cull_hidden = argc > 7 ? std::atoi(argv[7]) != 0 : true;
  SceneBuilder builder(sc);
  builder.set_frame_size(w, h);
  Renderer renderer(sc.ship, ro);
  struct Feed : RunObserver {
    SceneBuilder* b = nullptr;
    const ShipSimulation* last = nullptr;
    RenderScene scene;
    CameraKind camera{};
    double aspect = 1;
    void on_step(const ShipSimulation& sim) override {
      b->on_step(sim);
      scene = b->scene(sim, camera, aspect);   // the last step's scene is kept
    }
  } feed;
  feed.b = &builder;
  feed.camera = camera;
  feed.aspect = double(w) / h;
  run(sc, RunSettings{}, &feed);
  if (const char* lim = std::getenv("RFB_PIECES")) {   // experiment: only the pieces between A and B m from the eye
    double a = 0, b = 1e9;
    std::sscanf(lim, "%lf,%lf", &a, &b);
    auto filter = [&](RenderScene& v) {
      std::vector<std::uint32_t> keep;
      for (std::uint32_t i : v.visible_pieces) {
        const double d = (v.debris->pieces()[i].centre_E - Vec2(v.camera.eye.x(), v.camera.eye.y())).norm();
        if (d >= a && d < b) keep.push_back(i);
      }
      v.visible_pieces = keep;
    };
    filter(feed.scene);
    for (RenderScene& v : feed.scene.panels) filter(v);
  }
  renderer.draw(feed.scene);   // warm up (shader variants; a camera fixed to the ship makes its occlusion map at the second)
  renderer.draw(feed.scene);
  // batches of 10 draws: the least CPU per draw of a batch (other work on
  // the machine only ever adds to it) and the mean
  CALLGRIND_START_INSTRUMENTATION;
  unsigned long sum = 0;
  double best = 1e300, total = 0, wall = 0;
  int done = 0;
  while (done < n) {
    const int k = std::min(10, n - done);
    const double c0 = cpu_s();
    const auto w0 = std::chrono::steady_clock::now();
    for (int i = 0; i < k; ++i) sum += renderer.draw(feed.scene).rgba[static_cast<std::size_t>(i % 1000)];
    const double cpu = cpu_s() - c0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    best = std::min(best, cpu / k);
    total += cpu;
    done += k;
  }
  CALLGRIND_STOP_INSTRUMENTATION;
  // RENDER_FRAME_BENCH_PNG=path: the (last) frame, for comparing pictures before and after a change
  if (const char* png = std::getenv("RENDER_FRAME_BENCH_PNG")) write_png(png, renderer.draw(feed.scene));
  std::printf("render-frame-bench: %s %s t=%g %dx%d msaa %d cull %d: %d draws, %.2f ms CPU per draw (least of batches of 10; "
              "mean %.2f), %.2f ms wall, %zu triangles (%lu)\n",
              argv[1], argv[2], t, w, h, ro.samples, int(ro.cull_hidden), n, 1000 * best, 1000 * total / n, 1000 * wall / n,
              renderer.last_triangles(), sum % 7);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "render-frame-bench: %s\n", e.what());
  return 1;
}
