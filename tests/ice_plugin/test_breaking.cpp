// Bending failure and the ice edge update (MODEL.md §4.4, §4.9, Eq. 10).
#include "../support/edge_checks.hpp"
#include "../support/test_hulls.hpp"
#include "levelice/ice/ice_sheet.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace levelice;
using levelice::test::deg;

namespace {
// straight edge along y = 0 walking +x: intact ice at y > 0
IceEdge refined_line(double spacing) {
  IceEdge e(Vec2(-50, 0), Vec2(50, 0), spacing);
  Box2 b;
  b.expand({-20, -5});
  b.expand({20, 5});
  e.refine(b);
  return e;
}
IceEdge::NodeId node_near(const IceEdge& e, const Vec2& p) {
  IceEdge::NodeId best = e.head();
  for (IceEdge::NodeId k = e.head(); k != IceEdge::kNone; k = e.next(k))
    if ((e.position(k) - p).norm() < (e.position(best) - p).norm()) best = k;
  return best;
}
double polygon_area(const std::vector<Vec2>& p) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * std::abs(s);
}
}  // namespace

TEST_CASE("refinement puts nodes at the spacing only near the box", "[breaking][edge]") {
  IceEdge e = refined_line(0.1);
  // 40 m refined at 0.1 m plus the two long end pieces
  CHECK(e.node_count() == Approx(401 + 2).margin(2));
  const auto p = e.polyline();
  for (std::size_t i = 1; i + 2 < p.size(); ++i) CHECK((p[i + 1] - p[i]).norm() == Approx(0.1).margin(1e-9));
  // refining again adds nothing
  Box2 b;
  b.expand({-20, -5});
  b.expand({20, 5});
  CHECK(e.refine(b) == 0);
}

TEST_CASE("a wedge broken from a straight edge leaves a cusp arc of radius R", "[breaking][cusp]") {
  const double spacing = 0.1, R = 3.0;
  for (double depth : {0.0, 0.5}) {   // wedge centre on the edge, or 0.5 m into the ice
    IceEdge e = refined_line(spacing);
    const Vec2 c(0.3, depth);
    std::vector<Vec2> piece;
    const double removed = remove_wedge(e, node_near(e, Vec2(0.3, 0)), c, R, c, R, &piece);
    // the part of the disk above y = 0: pi R^2 minus the segment below the chord at distance depth
    const double below = R * R * std::acos(depth / R) - depth * std::sqrt(R * R - depth * depth);
    const double expected = std::numbers::pi * R * R - below;
    CHECK(removed == Approx(expected).epsilon(0.01));
    CHECK(polygon_area(piece) == Approx(removed).epsilon(1e-9));
    // new nodes: on the arc, spaced within [0.5, 1.5] spacing
    const auto p = e.polyline();
    std::size_t on_arc = 0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      const bool arc_i = std::abs((p[i] - c).norm() - R) < 1e-9;
      const bool arc_j = std::abs((p[i + 1] - c).norm() - R) < 1e-9;
      if (arc_i) ++on_arc;
      if (arc_i || arc_j) {
        const double d = (p[i + 1] - p[i]).norm();
        CHECK(d >= 0.5 * spacing);
        CHECK(d <= 1.5 * spacing);
      }
      // nothing left inside the wedge (its polygon's chords lie inside the
      // circle by at most the sagitta spacing^2 / (8 R))
      CHECK((p[i] - c).norm() >= R - spacing * spacing / (8 * R) - 1e-9);
    }
    CHECK(on_arc > 80);
    CHECK(test::self_intersections(p) == 0);
  }
}

TEST_CASE("the wedge of a long zone is the hull of the two end disks", "[breaking][cusp]") {
  const double spacing = 0.05;
  IceEdge e = refined_line(spacing);
  const Vec2 c1(-2, 0), c2(2, 0);
  const double r1 = 2.0, r2 = 3.0;
  const double removed = remove_wedge(e, node_near(e, Vec2(0, 0)), c1, r1, c2, r2, nullptr);
  // symmetric about the edge line: half the area of the convex hull of the disks,
  // computed from the hull of very finely sampled circles (independent of wedge_polygon)
  const auto fine = wedge_polygon(c1, r1, c2, r2, 1e-4);
  CHECK(removed == Approx(0.5 * polygon_area(fine)).epsilon(0.005));
  // analytic: with g = acos((r1 - r2)/d) = acos(-0.25), the hull is two
  // sectors (r2^2 g + r1^2 (pi - g)) and the trapezoid between the tangent
  // points, of area (r1 + r2) d sin(g)
  const double g = std::acos(-0.25);
  const double hull_area = r2 * r2 * g + r1 * r1 * (std::numbers::pi - g) + (r1 + r2) * 4.0 * std::sin(g);
  CHECK(removed == Approx(0.5 * hull_area).epsilon(0.005));
  CHECK(test::self_intersections(e.polyline()) == 0);
}

namespace {
struct TransitResult {
  std::size_t breaks = 0, steps = 0, far_conflicts = 0;
  double mean_f1 = 0;
  IceSheet sheet;
};

// The hull towed at constant speed along +x through ice whose edge is
// inclined by 10 degrees, starting 2 m ahead of the stem.
TransitResult towed(const Hull& hull, double h, double speed, double duration, double dt) {
  IceProperties ice;
  ice.thickness = h;
  IceSheet sheet = IceSheet::straight(IceModel::make(ice, WaterProperties{}),
                                      Vec2(hull.x_max() + 2.0, 0), 0.0, deg(10), 500.0, 0.1);
  TransitResult r{0, 0, 0, 0, std::move(sheet)};
  double sum = 0;
  const Twist2 nu{speed, 0, 0};
  for (double t = dt; t <= duration + 1e-9; t += dt) {
    const Pose2 pose{speed * t, 0, 0};
    r.sheet.prepare(hull, pose, 2.0);
    const IceEvaluation ev = r.sheet.evaluate(hull, pose, nu);
    const CommitStats st = r.sheet.commit(hull, ev, pose, nu, t);
    r.breaks += st.breaks;
    r.far_conflicts += st.far_conflicts;
    r.sheet.take_breaks();
    sum += ev.loads.tau(0);
    ++r.steps;
  }
  r.mean_f1 = sum / static_cast<double>(r.steps);
  return r;
}
}  // namespace

TEST_CASE("a long prescribed transit: 10 000 breaks, no self-intersection, no ice left in the channel",
          "[breaking][transit]") {
  const Hull hull = test::tor_viking_like_hull();
  const double speed = 5.0, duration = 520.0, dt = 0.01;
  TransitResult r = towed(hull, 0.5, speed, duration, dt);
  INFO("breaks " << r.breaks << " mean F1 " << r.mean_f1);
  CHECK(r.breaks >= 10000);
  CHECK(r.far_conflicts == 0);
  CHECK(r.mean_f1 < 0);
  const auto p = r.sheet.edge().polyline();
  CHECK(test::self_intersections(p) == 0);
  // the channel: from the initial edge to the stern, nothing inside the
  // hull's half-beam (9 m), and nothing inside the hull at the end
  const double stern = speed * duration + hull.x_min();
  std::size_t in_channel = 0, in_hull = 0;
  const Pose2 end{speed * duration, 0, 0};
  for (const Vec2& q : p) {
    if (q.x() > hull.x_max() + 40.0 && q.x() < stern && std::abs(q.y()) < 9.0 - 1e-3) ++in_channel;
    if (hull.contains(end.to_body(q))) ++in_hull;
  }
  CHECK(in_channel == 0);
  CHECK(in_hull < 200);   // only the ice being crushed now, at the bow
}

// remove_wedge keeps a memo of its inside tests by node id from call to call
// (WedgeScratch, a new stamp for every wedge): a wedge on an edge whose ids
// an earlier, different wedge tested must give, bit for bit, what it gives
// with nothing before it.  (A stale memo would change the segments found
// wholly inside the wedge, which do not change the edge that results: the
// segments crossing its boundary are found by the crossing tests, not by
// the memo.  So this checks that nothing else carries over.)
TEST_CASE("remove_wedge gives the same edge whatever wedge came before it", "[breaking][wedge]") {
  IceEdge base = refined_line(0.1);
  // a ragged edge: every node near the middle moved off the line
  for (IceEdge::NodeId k = base.next(base.head()); base.next(k) != IceEdge::kNone; k = base.next(k)) {
    const Vec2 p = base.position(k);
    if (std::abs(p.x()) < 10) base.move(k, Vec2(p.x(), 0.3 * std::sin(3 * p.x())));
  }
  const Vec2 c(0.3, 0.2);
  const IceEdge::NodeId start = node_near(base, Vec2(0.3, 0));
  IceEdge first = base, other = base, again = base;
  std::vector<Vec2> piece_first, piece_again;
  const double area_first = remove_wedge(first, start, c, 3.0, c, 3.0, &piece_first);
  // a smaller wedge on the same ids, then the first wedge again
  CHECK(remove_wedge(other, start, c, 1.5, c, 1.5, nullptr) > 0);
  const double area_again = remove_wedge(again, start, c, 3.0, c, 3.0, &piece_again);
  CHECK(area_first > 0);
  CHECK(area_again == area_first);
  CHECK(piece_again == piece_first);
  CHECK(again.polyline() == first.polyline());
}
