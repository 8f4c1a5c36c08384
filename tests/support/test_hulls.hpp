// Hulls for tests, built in code so that the ice tests do not depend on the
// file loader.
#pragma once

#include "levelice/ice/hull.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace levelice::test {

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

/// A pointed symmetric hull: stem at (10, 0) with slope `stem_slope`,
/// shoulders at (4, +-3) and stern corners at (-10, +-3), vertical elsewhere.
inline Hull wedge_hull(double stem_slope = deg(45)) {
  const double v = deg(90);
  std::vector<Vec2> p{{10, 0}, {4, 3}, {-10, 3}, {-10, -3}, {4, -3}, {10, 0}};
  std::vector<double> s{stem_slope, v, v, v, v, stem_slope};
  return Hull::make(p, s, "test", "hull.waterline");
}

/// A waterline like the Tor Viking II ship file's (scenes/ships): stem at
/// x = 37.6, bow y = 9 (1 - xi^p), xi = (x - 8)/29.6, entrance angle 30 deg,
/// parallel midbody to x = -15, stern narrowing to a 14 m transom at -39.5;
/// slope atan(tan 25 deg / sin alpha_local) on the bow, 90 deg elsewhere.
inline Hull tor_viking_like_hull() {
  const double p = std::tan(deg(30)) * 29.6 / 9.0;
  std::vector<Vec2> port;   // from the stem aft, y >= 0
  std::vector<double> slope;
  auto bow_y = [&](double x) { return 9.0 * (1.0 - std::pow((x - 8.0) / 29.6, p)); };
  auto bow_slope = [&](double x) {
    const double xi = (x - 8.0) / 29.6;
    const double dydx = 9.0 * p * std::pow(std::max(xi, 1e-12), p - 1) / 29.6;
    const double alpha = std::atan(dydx);
    return alpha < 1e-9 ? deg(90) : std::min(deg(90), std::atan(std::tan(deg(25)) / std::sin(alpha)));
  };
  for (double x = 37.6; x > 8.0 + 1e-9; x -= (x > 33.6 ? 0.5 : 1.0)) {
    port.emplace_back(x, x == 37.6 ? 0.0 : bow_y(x));
    slope.push_back(x == 37.6 ? std::atan(std::tan(deg(25)) / std::sin(deg(30))) : bow_slope(x));
  }
  port.emplace_back(8.0, 9.0);  slope.push_back(deg(90));
  port.emplace_back(-15.0, 9.0); slope.push_back(deg(90));
  for (double x = -16.5; x > -39.5; x -= 1.5) {
    port.emplace_back(x, 9.0 - 2.0 * std::pow((-15.0 - x) / 24.5, 2));
    slope.push_back(deg(90));
  }
  port.emplace_back(-39.5, 7.0); slope.push_back(deg(90));
  // full polygon: stem, port side aft, transom, starboard side forward, close
  std::vector<Vec2> pts(port.begin(), port.end());
  std::vector<double> sl(slope.begin(), slope.end());
  for (std::size_t i = port.size(); i-- > 1;) {
    pts.emplace_back(port[i].x(), -port[i].y());
    sl.push_back(slope[i]);
  }
  pts.push_back(pts.front());
  sl.push_back(sl.front());
  return Hull::make(pts, sl, "test", "hull.waterline");
}

}  // namespace levelice::test
