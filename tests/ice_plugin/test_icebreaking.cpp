// Contact detection and icebreaking forces (MODEL.md §4.1-4.10, Eq. 3-9).
#include "../support/test_hulls.hpp"
#include "levelice/ice/ice_sheet.hpp"
#include "levelice/ice/icebreaking.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace levelice;
using levelice::test::deg;

TEST_CASE("contact area Eq. 3 and Eq. 4 by hand, and their boundary", "[icebreaking][eq3][eq4]") {
  const double phi = deg(30), h = 0.6;
  // Eq. 3: Lc = 0.5, Lh = 2: Lc tan(phi) = 0.2887 <= h: A = 0.5*0.5*2/cos 30 = 0.57735
  CHECK(contact_area_triangle(0.5, 2.0, phi, h) == Approx(0.5773502691896257).epsilon(1e-12));
  // Eq. 4: Lc = 2: Lc tan(phi) = 1.1547 > h; h/tan(phi) = 1.03923;
  // A = 0.5 (2 + 2 (2 - 1.03923)/2) 0.6/0.5 = 0.5 * 2.96077 * 1.2 = 1.776462
  CHECK(contact_area_triangle(2.0, 2.0, phi, h) == Approx(1.7764617092752042).epsilon(1e-12));
  // continuous at the case boundary Lc = h / tan(phi)
  const double lc = h / std::tan(phi);
  CHECK(contact_area_triangle(lc * (1 - 1e-12), 2.0, phi, h) ==
        Approx(contact_area_triangle(lc * (1 + 1e-12), 2.0, phi, h)).epsilon(1e-9));
  // vertical side: the whole thickness is in contact as soon as Lc > 0
  CHECK(contact_area_triangle(0.3, 2.0, deg(90), h) == Approx(2.0 * h).epsilon(1e-9));
}

TEST_CASE("the area integral reproduces Eq. 3-4 for triangular profiles", "[icebreaking][eq3][eq4]") {
  const double h = 0.6;
  for (double phi_deg : {20.0, 43.0, 67.5, 85.0, 90.0}) {
    const double phi = deg(phi_deg);
    for (double lc : {0.05, 0.3, 1.0, 2.5}) {
      // a triangle of base Lh = 3 with its apex (depth Lc) at 1 m from one end:
      // two linear pieces 0 -> Lc over 1 m and Lc -> 0 over 2 m
      const double a = contact_area_linear(0, lc, 1.0, phi, h) + contact_area_linear(lc, 0, 2.0, phi, h);
      CHECK(a == Approx(contact_area_triangle(lc, 3.0, phi, h)).epsilon(1e-12));
    }
  }
}

TEST_CASE("a vertical side's area grows over the ramp depth instead of jumping to full thickness",
          "[icebreaking][eq3][eq4][ramp]") {
  // MODEL.md section 12, decision 21.  Eq. 3-4 reach the full thickness at
  // Lc = h cot phi: on a vertical side at once.
  const double h = 0.6, ramp = 0.02, v = deg(90);
  // piece of 2 m at a constant depth d: (h / sin phi) min(d / ramp, 1) per metre
  CHECK(contact_area_linear(1e-6, 1e-6, 2.0, v, h, ramp) == Approx(2.0 * h * 1e-6 / ramp).epsilon(1e-9));
  CHECK(contact_area_linear(0.01, 0.01, 2.0, v, h, ramp) == Approx(2.0 * h * 0.5).epsilon(1e-12));
  CHECK(contact_area_linear(0.03, 0.03, 2.0, v, h, ramp) == Approx(2.0 * h).epsilon(1e-12));
  // a piece from 0 to 0.04 m: half of it below the ramp (mean 1/2 of full), half above
  CHECK(contact_area_linear(0, 0.04, 2.0, v, h, ramp) == Approx(h * (0.5 + 1.0)).epsilon(1e-12));
  // without the ramp, Eq. 4 as printed: the full thickness at 1 micrometre
  CHECK(contact_area_linear(1e-6, 1e-6, 2.0, v, h, 0.0) == Approx(2.0 * h).epsilon(1e-9));
  // where h cot phi exceeds the ramp, Eq. 3-4 unchanged (h cot 85 deg = 0.0525 m)
  for (double lc : {0.01, 0.05, 0.3})
    CHECK(contact_area_linear(0, lc, 1.0, deg(85), h, ramp) + contact_area_linear(lc, 0, 2.0, deg(85), h, ramp) ==
          Approx(contact_area_triangle(lc, 3.0, deg(85), h)).epsilon(1e-12));
  // continuous at the ramp depth
  CHECK(contact_area_linear(ramp * (1 - 1e-9), ramp * (1 - 1e-9), 1.0, v, h, ramp) ==
        Approx(contact_area_linear(ramp * (1 + 1e-9), ramp * (1 + 1e-9), 1.0, v, h, ramp)).epsilon(1e-8));
}

TEST_CASE("a vertical side swaying into a wall: the force grows with the penetration", "[icebreaking][ramp]") {
  // wedge_hull: vertical side y = 3 over x in [-10, 4] (14 m); a straight
  // wall at y = 3 - d, sway 0.5 m/s into it.  Fcr = sigma_c h 14 m min(d/ramp, 1)
  // (the shoulder and transom corners add O(d^2)); vt = 0, so FH = Fcr.
  const Hull hull = test::wedge_hull(deg(60));
  IceProperties ice;
  ice.thickness = 0.5;
  REQUIRE(ice.min_ramp_depth == 0.02);
  auto sway_force = [&](double d, double ramp) {
    IceProperties i = ice;
    i.min_ramp_depth = ramp;
    IceSheet s(IceModel::make(i, WaterProperties{}), IceEdge(Vec2(-50, 3 - d), Vec2(50, 3 - d), 0.05));
    s.prepare(hull, Pose2{}, 1.0);
    return -s.evaluate(hull, Pose2{}, Twist2{0, 0.5, 0}).loads.tau(1);
  };
  const double full = 2.3e6 * 0.5 * 14.0;
  CHECK(sway_force(1e-6, 0.02) == Approx(full * 1e-6 / 0.02).epsilon(1e-3));
  CHECK(sway_force(0.005, 0.02) == Approx(full * 0.25).epsilon(2e-3));
  CHECK(sway_force(0.01, 0.02) == Approx(full * 0.5).epsilon(2e-3));
  CHECK(sway_force(0.04, 0.02) > full);
  // Eq. 4 as printed: 16 MN at a micrometre
  CHECK(sway_force(1e-6, 0.0) == Approx(full).epsilon(1e-3));
}

namespace {
// ice edge along x = x0 with intact ice at x > x0 (walking -y: ice on the left)
IceSheet sheet_at_x(double x0, double thickness, const Hull& hull, const Pose2& pose) {
  IceProperties ice;
  ice.thickness = thickness;
  IceSheet s(IceModel::make(ice, WaterProperties{}), IceEdge(Vec2(x0, 50), Vec2(x0, -50), 0.01));
  s.prepare(hull, pose, 1.0);
  return s;
}
}  // namespace

TEST_CASE("head-on impact at the stem: hand-computed forces and no sway by symmetry",
          "[icebreaking][stem]") {
  const Hull hull = test::wedge_hull(deg(45));   // stem segments slope (45+90)/2 = 67.5 deg
  const Pose2 pose{0, 0, 0};
  const IceSheet s = sheet_at_x(9.8, 0.5, hull, pose);   // stem at x = 10: 0.2 m into the ice
  const Twist2 nu{5, 0, 0};
  const IceEvaluation e = s.evaluate(hull, pose, nu);
  REQUIRE(e.contacts.zones.size() == 1);
  const ZoneLoad& z = e.loads.zones[0];
  REQUIRE(z.segments.size() == 2);
  // overlap: triangle (10,0) (9.8,0.1) (9.8,-0.1), 0.01 m^2 each side of the stem.
  // Depth below a stem segment <= 0.0894 m < h/tan(67.5) = 0.207 m: Eq. 3,
  // A = 2 * 0.01 / cos(67.5 deg) = 0.0522625 m^2, Fcr = 2.3 MPa * A = 120 203.8 N
  CHECK(z.area == Approx(0.052262518595055055).epsilon(1e-9));
  CHECK(z.crushing == Approx(120203.79276862662).epsilon(1e-9));
  // port segment: n = (1,2)/sqrt5, t = (-2,1)/sqrt5; vn = 2.23607, vt = -4.47214,
  // vn1 = vn cos(phi) = 0.855706; fH = mu Fcr vt / sqrt(vt^2+vn1^2) = -8854.65 N,
  // fV = 1694.26 N; FH = Fcr sin + fV cos = 56175.28 N; FV = Fcr cos - fV sin = 21434.70 N;
  // F1 = 2 (-FH n.x - fH t.x) = -66084.38 N
  CHECK(e.loads.tau(0) == Approx(-66084.37585205582).epsilon(1e-9));
  CHECK(z.vertical == Approx(2 * 21434.704264123102).epsilon(1e-9));
  CHECK(std::abs(e.loads.tau(1)) < 1e-9 * std::abs(e.loads.tau(0)));
  CHECK(std::abs(e.loads.tau(2)) < 1e-9 * std::abs(e.loads.tau(0)) * 10);
  // straight edge: opening angle pi, Pf = 3.1 * 0.55e6 * 0.25 = 426 250 N
  CHECK(z.opening_angle == Approx(std::numbers::pi).epsilon(1e-9));
  CHECK(z.failure_load == Approx(426250.0));
  CHECK_FALSE(z.breaks());
}

TEST_CASE("stem symmetry holds whatever the node positions", "[icebreaking][stem]") {
  const Hull hull = test::tor_viking_like_hull();
  // shift the edge by fractions of the spacing: nodes are no longer symmetric
  for (double shift : {0.0, 0.0013, 0.0271, 0.049}) {
    IceProperties ice;
    ice.thickness = 0.6;
    IceSheet s(IceModel::make(ice, WaterProperties{}),
               IceEdge(Vec2(37.0, 50 + shift), Vec2(37.0, -50 + shift), 0.1));
    s.prepare(hull, Pose2{}, 1.0);
    const IceEvaluation e = s.evaluate(hull, Pose2{}, Twist2{5, 0, 0});
    REQUIRE(e.contacts.zones.size() == 1);
    CHECK(e.loads.tau(0) < 0);
    CHECK(std::abs(e.loads.tau(1)) < 1e-9 * std::abs(e.loads.tau(0)));
  }
}

TEST_CASE("a deep bite at a sharp stem does not depend on where the stem's sides have nodes",
          "[icebreaking][stem][spacing]") {
  // MODEL.md section 12, decision 2.  Hulls with the same waterline: the
  // others have extra nodes on each side of the stem, on the straight side
  // (collinear, the same slope), and may start their numbering elsewhere.
  // The regions of the short segments end where the bisectors of the stem
  // and of the first extra node meet, L0 / cos(26.57 deg) behind the stem:
  // a straight edge deeper than that crosses the centreline between
  // segments that are not neighbours.  The contact area and forces must be
  // the same.  With three extra nodes a side there are fewer segments round
  // the stern than through the stem: the closure must still go the short
  // way along the waterline.
  const double v = deg(90), phi = deg(60);
  const Vec2 stem(10, 0), port(4, 3), stbd(4, -3);
  const Vec2 tp = (port - stem).normalized(), ts = (stbd - stem).normalized();
  auto make = [&](const std::vector<double>& extra, std::size_t start) {
    std::vector<Vec2> p{stem};
    std::vector<double> sl{phi};
    for (double e : extra) { p.push_back(stem + e * tp); sl.push_back(phi); }
    p.insert(p.end(), {port, {-10, 3}, {-10, -3}, stbd});
    sl.insert(sl.end(), {phi, v, v, phi});
    for (auto it = extra.rbegin(); it != extra.rend(); ++it) { p.push_back(stem + *it * ts); sl.push_back(phi); }
    std::rotate(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(start), p.end());
    std::rotate(sl.begin(), sl.begin() + static_cast<std::ptrdiff_t>(start), sl.end());
    p.push_back(p.front());
    sl.push_back(sl.front());
    return Hull::make(p, sl, "test", "hull.waterline");
  };
  const Hull plain = make({}, 0);
  struct Case { std::vector<double> extra; std::size_t start; };
  for (const Case& c : {Case{{0.3}, 0}, Case{{0.3, 0.6}, 0}, Case{{0.2, 0.45, 0.7}, 0}, Case{{0.3, 0.6}, 4},
                        Case{{0.2, 0.45, 0.7}, 2}}) {
    const Hull split = make(c.extra, c.start);
    for (double depth : {0.2, 0.5, 1.0, 2.0}) {
      CAPTURE(c.extra.size(), c.start, depth);
      const IceEvaluation a = sheet_at_x(10 - depth, 0.6, plain, Pose2{}).evaluate(plain, Pose2{}, Twist2{5, 0, 0});
      const IceEvaluation b = sheet_at_x(10 - depth, 0.6, split, Pose2{}).evaluate(split, Pose2{}, Twist2{5, 0, 0});
      REQUIRE(a.loads.zones.size() == 1);
      REQUIRE(b.loads.zones.size() == 1);
      // the overlap triangle, depth d and half-width d tan(26.57) = d / 2, below
      // sides at 60 deg: Eq. 3 while the depth below a side, d sin(26.57) <=
      // h / tan 60 (d <= 0.775 m), A = d^2 / 2 / cos 60 = d^2
      if (depth < 0.77) CHECK(a.loads.zones[0].area == Approx(depth * depth).epsilon(1e-9));
      CHECK(b.loads.zones[0].area == Approx(a.loads.zones[0].area).epsilon(2e-3));
      CHECK(b.loads.zones[0].vertical == Approx(a.loads.zones[0].vertical).epsilon(2e-3));
      CHECK(b.loads.tau(0) == Approx(a.loads.tau(0)).epsilon(2e-3));
      CHECK(std::abs(b.loads.tau(1)) < 1e-6 * std::abs(b.loads.tau(0)));
      CHECK(std::abs(b.loads.tau(2)) < 1e-5 * std::abs(b.loads.tau(0)));
    }
  }
}

TEST_CASE("friction has magnitude mu Fcr and opposes the sliding", "[icebreaking][eq6][eq7]") {
  const Hull hull = test::tor_viking_like_hull();
  IceProperties ice;
  IceSheet s(IceModel::make(ice, WaterProperties{}), IceEdge(Vec2(30.0, 50), Vec2(34.0, -50), 0.1));
  s.prepare(hull, Pose2{}, 1.0);
  for (const Twist2 nu : {Twist2{5, 0, 0}, Twist2{3, 0.5, 0.02}, Twist2{2, -0.4, -0.03}}) {
    const IceEvaluation e = s.evaluate(hull, Pose2{}, nu);
    REQUIRE(!e.loads.zones.empty());
    for (const ZoneLoad& z : e.loads.zones)
      for (const SegmentLoad& sl : z.segments) {
        CHECK(std::hypot(sl.friction_h, sl.friction_v) == Approx(ice.friction * sl.crushing));
        // fH has the sign of the tangential sliding; its force on the hull opposes it
        CHECK(sl.friction_h * sl.vt >= 0);
        const HullSegment& seg = hull.segment(sl.segment);
        CHECK(sl.force_B.dot(seg.t) * sl.vt <= 0);
        // the horizontal force pushes the hull out of the ice
        CHECK(sl.force_B.dot(seg.n) < 0);
      }
  }
}

TEST_CASE("below the smoothing speed friction grows with the sliding speed, so it never flips at rest",
          "[icebreaking][eq6][eq7][friction]") {
  // decision 24: |f| = mu Fcr min(s / s0, 1), s = |(vt, vn cos phi)|, s0 = 1 cm/s
  const Hull hull = test::tor_viking_like_hull();
  IceProperties ice;
  REQUIRE(ice.friction_smoothing_speed == 0.01);
  auto evaluate = [&](const Twist2& nu, double s0) {
    IceProperties i = ice;
    i.friction_smoothing_speed = s0;
    IceSheet s(IceModel::make(i, WaterProperties{}), IceEdge(Vec2(30.0, 50), Vec2(34.0, -50), 0.1));
    s.prepare(hull, Pose2{}, 1.0);
    return s.evaluate(hull, Pose2{}, nu);
  };
  int slow = 0, fast = 0;
  for (const Twist2 nu : {Twist2{0.004, 0, 0}, Twist2{0.02, 0.003, 0}, Twist2{0, 0.002, 1e-4}, Twist2{3, 0.5, 0.02}}) {
    const IceEvaluation e = evaluate(nu, 0.01);
    REQUIRE(!e.loads.zones.empty());
    for (const ZoneLoad& z : e.loads.zones)
      for (const SegmentLoad& sl : z.segments) {
        const HullSegment& seg = hull.segment(sl.segment);
        const double speed = std::hypot(sl.vt, sl.vn * seg.cos_phi);
        (speed < 0.01 ? slow : fast) += 1;
        CHECK(std::hypot(sl.friction_h, sl.friction_v) ==
              Approx(ice.friction * sl.crushing * std::min(speed / 0.01, 1.0)).epsilon(1e-12));
        CHECK(sl.friction_h * sl.vt >= 0);
      }
  }
  CHECK(slow > 0);
  CHECK(fast > 0);
  // a bow at rest against the edge, swaying by +-0.1 mm/s: the friction
  // turns over through zero (at most 1 % of mu Fcr each way); Eq. 6-7 as
  // printed (s0 = 0) switch the whole mu Fcr from one side to the other
  for (const double s0 : {0.01, 0.0}) {
    const IceEvaluation plus = evaluate(Twist2{0, 1e-4, 0}, s0), minus = evaluate(Twist2{0, -1e-4, 0}, s0);
    REQUIRE(plus.loads.zones.size() == minus.loads.zones.size());
    double ratio = 0;   // largest |fH(+) - fH(-)| / (mu Fcr) over the segments
    for (std::size_t k = 0; k < plus.loads.zones.size(); ++k)
      for (std::size_t j = 0; j < plus.loads.zones[k].segments.size(); ++j) {
        const SegmentLoad& p = plus.loads.zones[k].segments[j];
        const SegmentLoad& m = minus.loads.zones[k].segments[j];
        REQUIRE(p.crushing > 0);
        ratio = std::max(ratio, std::abs(p.friction_h - m.friction_h) / (ice.friction * p.crushing));
      }
    if (s0 > 0) CHECK(ratio <= 2e-4 / s0 * (1 + 1e-9));   // 2 (0.1 mm/s) / s0
    else CHECK(ratio > 1.0);                              // most of 2 mu Fcr
  }
}

TEST_CASE("a hull pushed into ice gets forces pushing it back", "[icebreaking][signs]") {
  const Hull hull = test::wedge_hull(deg(60));
  IceProperties ice;
  ice.thickness = 0.5;
  SECTION("sway into an ice wall on the port side") {
    // edge along y = 2.95 walking +x: ice on the left (y > 2.95)
    IceSheet s(IceModel::make(ice, WaterProperties{}), IceEdge(Vec2(-50, 2.95), Vec2(50, 2.95), 0.05));
    s.prepare(hull, Pose2{}, 1.0);
    const IceEvaluation e = s.evaluate(hull, Pose2{}, Twist2{0, 0.5, 0});
    REQUIRE(!e.contacts.zones.empty());
    CHECK(e.loads.tau(1) < 0);
    // vertical side: Fcr sin 90 = Fcr; contact 14 m + the shoulder taper, full thickness
    CHECK(-e.loads.tau(1) > 2.3e6 * 0.5 * 14.0);
  }
  SECTION("bow contact on the port side yaws the bow to starboard") {
    IceSheet s(IceModel::make(ice, WaterProperties{}), IceEdge(Vec2(0, 60), Vec2(12, -60), 0.05));
    s.prepare(hull, Pose2{}, 1.0);
    const IceEvaluation e = s.evaluate(hull, Pose2{}, Twist2{4, 0, 0});
    REQUIRE(!e.contacts.zones.empty());
    CHECK(e.loads.tau(0) < 0);
    CHECK(e.loads.tau(1) < 0);
    CHECK(e.loads.tau(2) < 0);
  }
  SECTION("evaluation is pure: calling it changes nothing") {
    IceSheet s(IceModel::make(ice, WaterProperties{}), IceEdge(Vec2(9.5, 50), Vec2(9.5, -50), 0.05));
    s.prepare(hull, Pose2{}, 1.0);
    const auto before = s.edge().polyline();
    const IceEvaluation a = s.evaluate(hull, Pose2{}, Twist2{5, 0, 0});
    const IceEvaluation b = s.evaluate(hull, Pose2{}, Twist2{5, 0, 0});
    CHECK(a.loads.tau == b.loads.tau);
    CHECK(s.edge().polyline() == before);
  }
}

TEST_CASE("contacts are runs of nodes strictly inside the hull", "[icebreaking][contacts]") {
  const Hull hull = test::wedge_hull();
  IceProperties ice;
  // a zig-zag edge that dips into the hull twice
  std::vector<Vec2> pts{{-30, 10}, {-5, 10}, {-5, 2}, {-3, 2}, {-3, 10}, {2, 10}, {2, 2.5},
                        {3, 2.5}, {3, 10}, {30, 10}};
  IceSheet s(IceModel::make(ice, WaterProperties{}), IceEdge(pts, 0.5));
  const IceEvaluation e = s.evaluate(hull, Pose2{}, Twist2{1, 0, 0});
  REQUIRE(e.contacts.zones.size() == 2);
  for (const ContactZone& z : e.contacts.zones) {
    CHECK(z.nodes.size() == 2);
    CHECK(z.path_B.size() == 4);
    CHECK(z.path_B.front().y() == Approx(3.0));   // enters through the side at y = 3
    CHECK(z.path_B.back().y() == Approx(3.0));
  }
  // the hull moved away: no contact
  const IceEvaluation far = s.evaluate(hull, Pose2{0, -20, 0}, Twist2{1, 0, 0});
  CHECK(far.contacts.zones.empty());
}

// ---- opening angle in front of the contact (MODEL.md section 12, decision 22)

namespace {
Vec2 polar(double r, double deg_angle) {
  return {r * std::cos(deg(deg_angle)), r * std::sin(deg(deg_angle))};
}
}  // namespace

TEST_CASE("theta in front: a straight edge pushed head-on or obliquely", "[icebreaking][theta]") {
  // ice at x > 0 (edge walked towards -y, ice on its left); chords R = 5 m
  const Vec2 fwd(0, -5), back(0, 5);
  CHECK(sector_in_front(fwd, back, Vec2(1, 0)) == Approx(std::numbers::pi));
  // the hull's normal 30 deg off the edge's normal: the part of the half-plane
  // of ice in front of the hull is 180 - 30 = 150 deg
  CHECK(sector_in_front(fwd, back, polar(1, 30)) == Approx(deg(150)));
  CHECK(sector_in_front(fwd, back, polar(1, -30)) == Approx(deg(150)));
}

TEST_CASE("theta in front: a cusp of 90 deg pointing at the hull", "[icebreaking][theta]") {
  // the horn's sides leave the contact at -45 and +45 deg: theta = 90 deg,
  // Pf = Cf (1/2)^2 sigma_f h^2, a quarter of the straight edge's
  const Vec2 fwd = polar(4, -45), back = polar(4, 45);
  CHECK(sector_in_front(fwd, back, Vec2(1, 0)) == Approx(deg(90)));
  // seen by a hull face turned 20 deg: still the whole horn (it lies in front)
  CHECK(sector_in_front(fwd, back, polar(1, 20)) == Approx(deg(90)));
  // and by a face turned 60 deg: the horn's side at -45 lies behind the face
  // (more than 90 deg from its normal): 45 + (90 - 60) = 75 deg
  CHECK(sector_in_front(fwd, back, polar(1, 60)) == Approx(deg(75)));
}

TEST_CASE("theta in front: an edge wrapped around the hull gives no wedge over 180 deg",
          "[icebreaking][theta]") {
  // crushed-ice clearing laid the edge along the bow: the chords run back at
  // -120 and +120 deg; the raw opening is 240 deg, the ice in front 180 deg
  CHECK(sector_in_front(polar(4, -120), polar(4, 120), Vec2(1, 0)) == Approx(deg(180)));
  // wrapped unevenly: -150 and +60 deg (raw 210 deg): in front, -90 ... 60 = 150 deg
  CHECK(sector_in_front(polar(4, -150), polar(4, 60), Vec2(1, 0)) == Approx(deg(150)));
  // never more than pi, whatever the chords
  for (int a = -180; a < 180; a += 7)
    for (int b = -180; b < 180; b += 11)
      for (int n = 0; n < 360; n += 45) {
        const double t = sector_in_front(polar(1, a), polar(1, b), polar(1, n));
        REQUIRE(t >= 0);
        REQUIRE(t <= std::numbers::pi + 1e-12);
      }
}

TEST_CASE("theta in front on an ice edge: straight edge pi, V notch behind the contact",
          "[icebreaking][theta]") {
  // a straight edge: every node of it sees pi
  std::vector<Vec2> pts;
  for (int i = 0; i <= 100; ++i) pts.emplace_back(0.0, 5.0 - 0.1 * i);
  const IceEdge straight(pts, 0.1);
  const IceEdge::NodeId mid = [&] {
    IceEdge::NodeId k = straight.head();
    for (int i = 0; i < 50; ++i) k = straight.next(k);
    return k;
  }();
  CHECK(opening_angle_in_front(straight, mid, 2.0, Vec2(1, 0)) == Approx(std::numbers::pi));
  CHECK(opening_angle(straight, mid, 2.0) == Approx(std::numbers::pi));
  // an edge that folds back around the contact (a wrapped bow): opening_angle
  // measures 270 deg, the ice in front of the hull is 180 deg
  std::vector<Vec2> wrap;
  for (int i = 0; i <= 30; ++i) wrap.emplace_back(-3.0 + 0.1 * i, 3.0 - 0.1 * i);   // from (-3, 3) to (0, 0)
  for (int i = 1; i <= 30; ++i) wrap.emplace_back(-0.1 * i, -0.1 * i);               // on to (-3, -3)
  const IceEdge wrapped(wrap, 0.1);
  IceEdge::NodeId c = wrapped.head();
  for (int i = 0; i < 30; ++i) c = wrapped.next(c);
  REQUIRE(wrapped.position(c).norm() < 1e-12);
  CHECK(opening_angle(wrapped, c, 2.0) == Approx(deg(270)));
  CHECK(opening_angle_in_front(wrapped, c, 2.0, Vec2(1, 0)) == Approx(deg(180)));
}
