// Hull waterline: validation and point queries (MODEL.md §3).
#include "../support/test_hulls.hpp"
#include "levelice/error.hpp"
#include "levelice/ice/hull.hpp"

#include <catch2/catch.hpp>

using namespace levelice;
using levelice::test::deg;
using Catch::Matchers::Contains;

namespace {
std::vector<double> slopes(std::size_t n, double d = 60) { return std::vector<double>(n, deg(d)); }
}  // namespace

TEST_CASE("point in polygon on a concave hull and on its edges", "[hull]") {
  // an L-shaped (concave) waterline, counter-clockwise
  std::vector<Vec2> p{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {0, 3}, {0, 0}};
  const Hull h = Hull::make(p, slopes(p.size()), "test");
  CHECK(h.contains({0.5, 0.5}));
  CHECK(h.contains({3.5, 0.5}));
  CHECK(h.contains({0.5, 2.5}));
  CHECK_FALSE(h.contains({2, 2}));     // in the notch
  CHECK_FALSE(h.contains({5, 0.5}));
  // exactly on an edge or a vertex: touching, not penetrating
  CHECK_FALSE(h.contains({2, 0}));
  CHECK_FALSE(h.contains({2, 1}));
  CHECK_FALSE(h.contains({1, 2}));
  CHECK_FALSE(h.contains({1, 1}));
  CHECK_FALSE(h.contains({4, 0.5}));
  CHECK(h.contains({2, 1 - 1e-6}));
  CHECK_FALSE(h.contains({2, 1 + 1e-6}));
  CHECK(h.area() == Approx(4 + 2));
}

TEST_CASE("hull segments carry outward normals and the node slopes", "[hull]") {
  const Hull h = test::wedge_hull(deg(30));
  for (std::size_t j = 0; j < h.size(); ++j) {
    const HullSegment& s = h.segment(j);
    const Vec2 mid = 0.5 * (s.a + s.b);
    CHECK(h.contains(mid - 1e-3 * s.n));
    CHECK_FALSE(h.contains(mid + 1e-3 * s.n));
  }
  CHECK(h.segment(0).slope == Approx(0.5 * (deg(30) + deg(90))));
  CHECK(h.max_beam() == Approx(6));
}

TEST_CASE("bad waterlines are refused naming the file, the key and the rule", "[hull][validation]") {
  const std::vector<Vec2> good{{0, 0}, {2, 0}, {2, 1}, {0, 1}, {0, 0}};
  CHECK_NOTHROW(Hull::make(good, slopes(5), "ship.toml"));
  // not closed
  std::vector<Vec2> open{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  REQUIRE_THROWS_WITH(Hull::make(open, slopes(4), "ship.toml"),
                      Contains("ship.toml") && Contains("hull.waterline") && Contains("not closed"));
  // self-intersecting (a bow tie)
  std::vector<Vec2> bowtie{{0, 0}, {2, 1}, {2, 0}, {0, 1}, {0, 0}};
  REQUIRE_THROWS_WITH(Hull::make(bowtie, slopes(5), "ship.toml"),
                      Contains("hull.waterline") && Contains("intersects itself"));
  // clockwise
  std::vector<Vec2> cw{{0, 0}, {0, 1}, {2, 1}, {2, 0}, {0, 0}};
  REQUIRE_THROWS_WITH(Hull::make(cw, slopes(5), "ship.toml"), Contains("counter-clockwise"));
  // fewer than 3 nodes
  std::vector<Vec2> two{{0, 0}, {1, 0}, {0, 0}};
  REQUIRE_THROWS_WITH(Hull::make(two, slopes(3), "ship.toml"), Contains("at least 3"));
  // slope angle outside (0, 90] deg
  auto s = slopes(5);
  s[2] = 0;
  REQUIRE_THROWS_WITH(Hull::make(good, s, "ship.toml"), Contains("(0, 90] deg"));
  s[2] = deg(91);
  REQUIRE_THROWS_WITH(Hull::make(good, s, "ship.toml"), Contains("(0, 90] deg"));
  s[2] = deg(90);
  CHECK_NOTHROW(Hull::make(good, s, "ship.toml"));
  // one slope per node
  REQUIRE_THROWS_WITH(Hull::make(good, slopes(4), "ship.toml"), Contains("one slope angle per node"));
  try {
    Hull::make(cw, slopes(5), "ship.toml");
  } catch (const InputError& e) {
    CHECK(e.where() == "ship.toml");
    CHECK(e.key() == "hull.waterline");
  }
}

TEST_CASE("the Tor Viking II-like test hull is valid and symmetric", "[hull]") {
  const Hull h = test::tor_viking_like_hull();
  CHECK(h.x_max() == Approx(37.6));
  CHECK(h.x_min() == Approx(-39.5));
  CHECK(h.max_beam() == Approx(18.0));
  CHECK(h.node_slope(0) == Approx(deg(43.0)).margin(deg(0.05)));
  for (std::size_t i = 1; i < h.size(); ++i) {
    const Vec2 q = h.node(i);
    CHECK(h.node(h.size() - i).x() == Approx(q.x()));
    CHECK(h.node(h.size() - i).y() == Approx(-q.y()));
  }
}
