// libFuzzer target: hull polygons (the geometry input of a ship file's
// [hull] waterline) and the ice core's queries on the hulls it accepts.
// Bytes -> (x, y, slope) triples of bounded doubles; Hull::make must accept
// a valid polygon or throw InputError; on an accepted hull, point queries,
// an ice sheet's refine/evaluate/commit at a few poses must neither crash
// nor produce non-finite forces.
#include "levelice/error.hpp"
#include "levelice/ice/hull.hpp"
#include "levelice/ice/ice_sheet.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace levelice;

namespace {
double take(const std::uint8_t*& p, const std::uint8_t* end, double lo, double hi) {
  std::uint16_t v = 0;
  if (p + 2 <= end) {
    std::memcpy(&v, p, 2);
    p += 2;
  }
  return lo + (hi - lo) * static_cast<double>(v) / 65535.0;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t* p = data;
  const std::uint8_t* end = data + size;
  std::vector<Vec2> pts;
  std::vector<double> slopes;
  while (end - p >= 6 && pts.size() < 200) {
    const double x = take(p, end, -60, 60), y = take(p, end, -15, 15);
    pts.emplace_back(x, y);
    slopes.push_back(take(p, end, -0.2, 1.8));  // rad, partly out of (0, pi/2]
  }
  if (!pts.empty() && (size % 2 == 0)) {  // half the inputs closed as the file format asks
    pts.push_back(pts.front());
    slopes.push_back(slopes.front());
  }
  try {
    const Hull hull = Hull::make(pts, slopes, "fuzz", "hull.waterline");
    for (int i = 0; i < 8; ++i) {
      const Vec2 q(-70 + 20 * i, -10 + 3 * i);
      (void)hull.contains(q);
      double d = 0;
      (void)hull.nearest_segment(q, &d);
      if (!std::isfinite(d)) std::abort();
    }
    IceProperties ice;
    ice.thickness = 0.6;
    const IceModel model = IceModel::make(ice, WaterProperties{});
    IceSheet sheet = IceSheet::straight(model, Vec2(hull.x_max() + 0.5, 0), 0, 0.17, 50, 0.2);
    for (int k = 0; k < 6; ++k) {
      const Pose2 pose{0.4 * k, 0.05 * k, 0.02 * k};
      const Twist2 nu{5, 0.1, 0.01};
      sheet.prepare(hull, pose, 2.0);
      const IceEvaluation ev = sheet.evaluate(hull, pose, nu);
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(ev.loads.tau(c))) std::abort();
      sheet.commit(hull, ev, pose, nu, 0.1 * k);
    }
  } catch (const InputError&) {
    // refused with a message: fine
  }
  return 0;
}
