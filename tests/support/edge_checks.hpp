// Geometric checks of an ice edge for tests.
#pragma once

#include "levelice/ice/geometry.hpp"

#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace levelice::test {

/// Number of pairs of non-adjacent segments of the open polyline that
/// intersect (uniform grid hashing; cell >= longest segment).
inline std::size_t self_intersections(const std::vector<Vec2>& p, double cell = 1.0) {
  const std::size_t n = p.size();
  std::map<std::pair<long, long>, std::vector<std::size_t>> grid;
  auto key = [&](const Vec2& q) {
    return std::make_pair(static_cast<long>(std::floor(q.x() / cell)),
                          static_cast<long>(std::floor(q.y() / cell)));
  };
  std::vector<std::size_t> long_segments;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if ((p[i + 1] - p[i]).norm() > cell) { long_segments.push_back(i); continue; }
    grid[key(p[i])].push_back(i);
  }
  auto hit = [&](std::size_t i, std::size_t j) {
    if (j == i || j + 1 == i || i + 1 == j) return false;
    const Vec2 &a = p[i], &b = p[i + 1], &c = p[j], &d = p[j + 1];
    const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
    const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
    return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
  };
  std::size_t count = 0;
  for (const auto& [k, segs] : grid) {
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        auto it = grid.find({k.first + dx, k.second + dy});
        if (it == grid.end()) continue;
        for (std::size_t i : segs)
          for (std::size_t j : it->second)
            if (i < j && hit(i, j)) ++count;
      }
  }
  for (std::size_t i : long_segments)
    for (std::size_t j = 0; j + 1 < n; ++j)
      if (j != i && (j > i || (p[j + 1] - p[j]).norm() <= cell) && hit(i, j)) ++count;
  return count;
}

}  // namespace levelice::test
