// The fast paths of the ice module give the answers of the plain ones
// (issue 8: speed without changing results): the hull's query grid against
// the scans over every segment, the contact cache against the plain contact
// search along a prescribed transit with breaks, the chunked broadphase
// against a brute-force box test, order keys against the ids the pool hands
// out, and forgetting far ice against keeping it; the memos of the loads'
// evaluation (nearest segments, the opening angle's chords) against none.
#include "../support/test_hulls.hpp"
#include "levelice/ice/ice_edge.hpp"
#include "levelice/ice/ice_sheet.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

using namespace levelice;
using levelice::test::deg;

namespace {

// An L-shaped (concave) waterline with a sharp stem, for the grid tests.
Hull concave_hull() {
  const std::vector<Vec2> p{{0, 0}, {40, 0}, {48, 3}, {40, 6}, {12, 6}, {12, 14}, {0, 14}, {0, 0}};
  return Hull::make(p, std::vector<double>(p.size(), deg(60)), "test");
}

// The waterline crossing by brute force: largest t over all segments.
double crossing_scan(const Hull& h, const Vec2& p, const Vec2& q) {
  const Vec2 d = q - p;
  double best = -1;
  for (const HullSegment& s : h.segments()) {
    const Vec2 e = s.b - s.a;
    const double den = cross(d, e);
    if (std::abs(den) < 1e-300) continue;
    const Vec2 w = s.a - p;
    const double t = cross(w, e) / den, u = cross(w, d) / den;
    if (t >= 0 && t <= 1 && u >= 0 && u <= 1 && t > best) best = t;
  }
  return best;
}

bool same_contacts(const ContactSet& a, const ContactSet& b) {
  if (a.zones.size() != b.zones.size()) return false;
  for (std::size_t k = 0; k < a.zones.size(); ++k)
    if (a.zones[k].nodes != b.zones[k].nodes || a.zones[k].path_B != b.zones[k].path_B) return false;
  return true;
}

// Every field of the loads, bit for bit.
bool same_loads(const IceLoads& a, const IceLoads& b) {
  if (a.tau != b.tau || a.area != b.area || a.zones.size() != b.zones.size()) return false;
  for (std::size_t k = 0; k < a.zones.size(); ++k) {
    const ZoneLoad& x = a.zones[k];
    const ZoneLoad& y = b.zones[k];
    if (x.area != y.area || x.crushing != y.crushing || x.vertical != y.vertical || x.force_B != y.force_B ||
        x.moment != y.moment || x.radius_first != y.radius_first || x.radius_last != y.radius_last ||
        x.opening_angle != y.opening_angle || x.radius_factor != y.radius_factor ||
        x.thickness != y.thickness || x.failure_load != y.failure_load || x.first_E != y.first_E ||
        x.last_E != y.last_E || x.segments.size() != y.segments.size())
      return false;
    for (std::size_t i = 0; i < x.segments.size(); ++i) {
      const SegmentLoad& u = x.segments[i];
      const SegmentLoad& v = y.segments[i];
      if (u.segment != v.segment || u.area != v.area || u.depth != v.depth || u.length != v.length ||
          u.point_B != v.point_B || u.vn != v.vn || u.vt != v.vt || u.crushing != v.crushing ||
          u.friction_h != v.friction_h || u.friction_v != v.friction_v || u.horizontal != v.horizontal ||
          u.vertical != v.vertical || u.force_B != v.force_B)
        return false;
    }
  }
  return true;
}


/// A straight 500 m sheet of ice of `thickness` 2 m ahead of the hull's
/// stem, its edge at `edge_deg` to the course, nodes 0.1 m apart.
IceSheet sheet_ahead(const Hull& hull, double thickness, double edge_deg) {
  IceProperties ice;
  ice.thickness = thickness;
  return IceSheet::straight(IceModel::make(ice, WaterProperties{}), Vec2(hull.x_max() + 2.0, 0), 0.0,
                            deg(edge_deg), 500.0, 0.1);
}

/// The wavering course of the cache and commit tests at time t: 5 m/s
/// ahead, sway and yaw oscillating.
/// Uniform random points in the hull's box grown by 3 m on every side (x
/// drawn before y).
struct AroundHull {
  std::uniform_real_distribution<double> x, y;
  explicit AroundHull(const Hull& h)
      : x(h.bounds().lo.x() - 3, h.bounds().hi.x() + 3), y(h.bounds().lo.y() - 3, h.bounds().hi.y() + 3) {}
  Vec2 operator()(std::mt19937_64& rng) {
    const double px = x(rng);
    const double py = y(rng);
    return {px, py};
  }
};

Pose2 wavering_pose(double t) { return {5.0 * t, 0.8 * std::sin(0.3 * t), 0.02 * std::sin(0.2 * t)}; }
Twist2 wavering_twist(double t) { return {5.0, 0.24 * std::cos(0.3 * t), 0.004 * std::cos(0.2 * t)}; }

}  // namespace

TEST_CASE("nearest_segment and contains through memos give the scans' answers along wandering points",
          "[hull][fast]") {
  for (const Hull& h : {test::tor_viking_like_hull(), concave_hull(), test::wedge_hull(deg(30))}) {
    std::mt19937_64 rng(11);
    AroundHull around(h);
    std::uniform_real_distribution<double> unit(-1, 1);
    std::uniform_int_distribution<int> scale(0, 9);
    long mismatches = 0;
    for (int walk = 0; walk < 400; ++walk) {
      Hull::NearestMemo memo;
      Hull::ContainsMemo inside_memo;
      Vec2 p = around(rng);
      if (walk % 4 == 0) p = h.node(static_cast<std::size_t>(walk) % h.size());   // from a node
      for (int i = 0; i < 100; ++i) {
        // steps from 1e-9 m to 1 m, and now and then the point itself again
        const double len = std::pow(10.0, -scale(rng));
        if (i % 7 != 3) p += len * Vec2(unit(rng), unit(rng));
        if (h.nearest_segment(p, memo) != h.nearest_scan(p)) ++mismatches;
        if (h.contains(p, inside_memo) != h.contains_scan(p)) ++mismatches;
      }
    }
    CHECK(mismatches == 0);
  }
}

TEST_CASE("nearest_segment through a memo along slow walks across the grid's cells near the waterline",
          "[hull][fast]") {
  // the memo holds across cells (issue 20): steps of 1 mm to 3 cm, as a
  // contact node moves between evaluations, from near the waterline
  for (const Hull& h : {test::tor_viking_like_hull(), concave_hull(), test::wedge_hull(deg(30))}) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> off(-0.5, 0.5), unit(-1, 1), len(1e-3, 3e-2);
    long mismatches = 0, steps = 0;
    for (int walk = 0; walk < 200; ++walk) {
      const HullSegment& s = h.segment(static_cast<std::size_t>(walk * 7) % h.size());
      Vec2 p = s.a + 0.5 * s.length * s.t + off(rng) * s.n;
      const Vec2 drift(unit(rng), unit(rng));
      Hull::NearestMemo memo;
      for (int i = 0; i < 300; ++i, ++steps) {
        p += len(rng) * (drift + 0.3 * Vec2(unit(rng), unit(rng)));
        if (h.nearest_segment(p, memo) != h.nearest_scan(p)) ++mismatches;
      }
    }
    CHECK(mismatches == 0);
    CHECK(steps == 60000);
  }
}

TEST_CASE("contains through a memo remembers contains() and nearest_segment()'s distance, bit for bit",
          "[hull][fast]") {
  // a miss near the waterline searches once for both (issue 20): the memo
  // it leaves must be the one of contains(p) and nearest_segment(p, &d)
  // (always inside; outside, unless beyond a supporting line)
  for (const Hull& h : {test::tor_viking_like_hull(), concave_hull(), test::wedge_hull(deg(30))}) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> near(-0.3, 0.3), along(0, 1), tiny(-1e-8, 1e-8);
    long remembered = 0, mismatches = 0;
    for (int i = 0; i < 40000; ++i) {
      const HullSegment& s = h.segment(static_cast<std::size_t>(i) % h.size());
      Vec2 p = s.a + (along(rng) * s.length) * s.t + (i % 3 == 0 ? tiny(rng) : near(rng)) * s.n;
      if (i % 11 == 5) p = s.a;   // exactly on a node
      Hull::ContainsMemo m;
      const bool in = h.contains(p, m);
      if (in != h.contains(p) || in != h.contains_scan(p)) ++mismatches;
      if (m.hull == 0) ++mismatches;   // every test is remembered
      double d = -1;
      h.nearest_segment(p, &d);
      const double slack = 1e-9 * (1.0 + h.radius() + std::abs(p.x()) + std::abs(p.y()));
      // searched near the waterline: the distance less 1e-9 m; answered by
      // the grid: its lower bound of the distance, less 1e-9 m; by the box:
      // how far beyond its side (at most the distance: the hull is inside)
      if (m.p != p || m.inside != in || m.radius > d - slack) ++mismatches;
      // (inside: outside points beyond a supporting line are answered
      // without the search, their memo's radius how far beyond it they are)
      if (in && m.radius == d - 1e-9 - slack) ++remembered;
    }
    CHECK(mismatches == 0);
    CHECK(remembered > 5000);
  }
}

TEST_CASE("contains through a memo: the answer holds out to the remembered radius of the box and the grid",
          "[hull][fast]") {
  // the box's and the grid's quick answers are remembered with a radius of
  // their own (how far beyond a side of the box, the cell's dlo): every
  // point nearer than it to the tested one must have the same answer
  for (const Hull& h : {test::tor_viking_like_hull(), concave_hull(), test::wedge_hull(deg(30))}) {
    std::mt19937_64 rng(17);
    AroundHull around(h);
    std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), frac(0.9, 1.0);
    long quick = 0, mismatches = 0;
    for (int i = 0; i < 20000; ++i) {
      const Vec2 p = around(rng);
      Hull::ContainsMemo m;
      const bool in = h.contains(p, m);
      if (in != h.contains_scan(p) || m.hull == 0) ++mismatches;
      if (!(m.radius > 0)) continue;
      double d = -1;
      h.nearest_segment(p, &d);
      const double slack = 1e-9 * (1.0 + h.radius() + std::abs(p.x()) + std::abs(p.y()));
      if (m.radius != d - 1e-9 - slack) ++quick;
      for (int k = 0; k < 8; ++k) {   // out to (just inside) the radius, all around
        const double a = angle(rng), r = (k == 0 ? 0.999999 : frac(rng)) * m.radius;
        const Vec2 q = p + r * Vec2(std::cos(a), std::sin(a));
        Hull::ContainsMemo again = m;
        if (h.contains_scan(q) != in || h.contains(q) != in || h.contains(q, again) != in) ++mismatches;
      }
    }
    CHECK(mismatches == 0);
    CHECK(quick > 5000);
  }
}

TEST_CASE("contains beyond a supporting line of the waterline gives the scan's answer", "[hull][fast]") {
  // (issue 20) a point near the waterline but beyond the line of a segment
  // that supports the hull is answered outside without the crossing parity.
  // Which segments support: all of a convex waterline; of the L-shaped one
  // all but the two of its notch (y = 6 from x = 40 to 12, x = 12 from
  // y = 6 to 14), whose lines cut through the hull
  const Hull tv = test::tor_viking_like_hull();
  for (std::size_t j = 0; j < tv.size(); ++j) CHECK(tv.supports(j));
  const Hull l = concave_hull();
  for (std::size_t j = 0; j < l.size(); ++j) CHECK(l.supports(j) == (j != 3 && j != 4));
  // points at every decade of distance from 1e-10 m to 1 m on both sides of
  // every segment, along it and past its ends: the answers with and without
  // a memo are the scan's, and a memo's answer holds within its radius
  for (const Hull& h : {tv, l, test::wedge_hull(deg(30))}) {
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> along(-0.2, 1.2), unit(0, 1);
    long outside = 0, mismatches = 0;
    for (int i = 0; i < 60000; ++i) {
      const HullSegment& s = h.segment(static_cast<std::size_t>(i) % h.size());
      const double off = std::pow(10.0, -10.0 + 10.0 * unit(rng)) * (i % 2 == 0 ? 1.0 : -1.0);
      const Vec2 p = s.a + (along(rng) * s.length) * s.t + off * s.n;
      Hull::ContainsMemo m;
      const bool in = h.contains(p, m);
      if (in != h.contains_scan(p) || h.contains(p) != in) ++mismatches;
      outside += !in;
      if (m.radius > 0) {
        const Vec2 q = p + (0.999 * m.radius) * Vec2(std::cos(i * 0.7), std::sin(i * 0.7));
        Hull::ContainsMemo again = m;
        if (h.contains_scan(q) != in || h.contains(q, again) != in) ++mismatches;
      }
    }
    CHECK(mismatches == 0);
    CHECK(outside > 25000);
  }
}

TEST_CASE("the hull's query grid gives the scans' answers bit for bit", "[hull][fast]") {
  for (const Hull& h : {test::tor_viking_like_hull(), concave_hull(), test::wedge_hull(deg(30))}) {
    std::mt19937_64 rng(42);
    AroundHull around(h);
    std::uniform_real_distribution<double> small(-1e-6, 1e-6), step(-0.3, 0.3);
    long inside = 0, mismatches = 0;
    for (int i = 0; i < 40000; ++i) {
      Vec2 p = around(rng);
      if (i % 4 == 0) {   // on and very near the waterline, where the grid has to fall back
        const HullSegment& s = h.segment(static_cast<std::size_t>(i / 4) % h.size());
        p = s.a + (0.37 * s.length) * s.t + small(rng) * s.n;
      }
      if (i % 8 == 1) p = h.node(static_cast<std::size_t>(i) % h.size());   // exactly on nodes
      const bool c = h.contains(p);
      inside += c;
      double d1 = -1, d2 = -2;
      const std::size_t j1 = h.nearest_segment(p, &d1), j2 = h.nearest_scan(p, &d2);
      if (c != h.contains_scan(p) || j1 != j2 || d1 != d2) ++mismatches;
      const Vec2 q = p + Vec2(step(rng), step(rng));
      if (h.last_crossing(p, q) != crossing_scan(h, p, q)) ++mismatches;
    }
    CHECK(mismatches == 0);
    CHECK(inside > 1000);   // the test saw both sides
  }
}

TEST_CASE("the contact cache finds the plain search's contacts along a transit with breaks",
          "[contacts][fast]") {
  const Hull hull = test::tor_viking_like_hull();
  IceSheet sheet = sheet_ahead(hull, 0.5, 10);
  // a wavering course (surge, sway, yaw), several evaluations per step at
  // nearby poses as the stepper makes them, and a far jump now and then
  const double dt = 0.01;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-2e-3, 2e-3);
  long compared = 0, different = 0, different_loads = 0, contacts = 0, broadphase = 0;
  std::size_t breaks = 0;
  for (int k = 1; k <= 1200; ++k) {
    const double t = k * dt;
    const Pose2 pose = wavering_pose(t);
    const Twist2 nu = wavering_twist(t);
    sheet.prepare(hull, pose, 2.0);
    IceEvaluation ev;
    for (int it = 0; it < 3; ++it) {
      const Pose2 trial{pose.x + jitter(rng), pose.y + jitter(rng), pose.psi + 1e-3 * jitter(rng)};
      ev = sheet.evaluate(hull, trial, nu);
      const ContactSet plain = find_contacts(sheet.edge(), hull, trial);
      ++compared;
      if (!same_contacts(ev.contacts, plain)) ++different;
      // the sheet's loads (through its memos) are those of the plain evaluation
      IceLoads plain_loads;
      evaluate_icebreaking(sheet.model(), hull, sheet.edge(), plain, trial, nu, sheet.drift_E, plain_loads);
      if (!same_loads(ev.loads, plain_loads)) ++different_loads;
      contacts += static_cast<long>(plain.nodes_in_contact());
      broadphase += static_cast<long>(plain.candidates);
    }
    ev = sheet.evaluate(hull, pose, nu);
    breaks += sheet.commit(hull, ev, pose, nu, t).breaks;
    sheet.take_breaks();
  }
  INFO("breaks " << breaks << ", contact nodes " << contacts);
  CHECK(different == 0);
  CHECK(different_loads == 0);
  CHECK(breaks > 100);       // the edge was edited a lot under the cache
  CHECK(contacts > 10000);
  CHECK(sheet.profile().cache_rebuilds > 10);
  // and it tested far fewer nodes than the broadphase returns segments
  CHECK(sheet.profile().tested_nodes < broadphase / 3);
}

TEST_CASE("a repeated contact search at a pose moved by micrometres finds the plain search's contacts",
          "[contacts][fast]") {
  // (issue 20) the Newmark iteration's next trial of a step moves the hull
  // by well under a millimetre in an unchanged edge: the cache then takes
  // the last search's nodes without testing them when every node's answer
  // is sure to hold (ContactCache::repeated).  Each step here: a search at
  // the step's pose, then repeats moved by 1e-9 .. 1e-3 m (and the like in
  // yaw over the hull's radius), each compared with the plain search; a
  // commit edits the edge between steps.  Cleared crushed ice lies 1e-6 m
  // outside the waterline, so the larger moves must fall back to testing.
  const Hull hull = test::tor_viking_like_hull();
  IceSheet sheet = sheet_ahead(hull, 0.5, 10);
  const double dt = 0.01;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0, 1), sign(-1, 1);
  long compared = 0, different = 0, contacts = 0;
  std::size_t breaks = 0;
  for (int k = 1; k <= 800; ++k) {
    const double t = k * dt;
    const Pose2 pose = wavering_pose(t);
    const Twist2 nu = wavering_twist(t);
    sheet.prepare(hull, pose, 2.0);
    IceEvaluation ev = sheet.evaluate(hull, pose, nu);
    for (int it = 0; it < 4; ++it) {
      const double move = std::pow(10.0, -9.0 + 6.0 * unit(rng));
      const Pose2 trial{pose.x + move * sign(rng), pose.y + move * sign(rng),
                        pose.psi + move * sign(rng) / hull.radius()};
      ev = sheet.evaluate(hull, trial, nu);
      const ContactSet plain = find_contacts(sheet.edge(), hull, trial);
      ++compared;
      if (!same_contacts(ev.contacts, plain)) ++different;
      contacts += static_cast<long>(plain.nodes_in_contact());
    }
    ev = sheet.evaluate(hull, pose, nu);
    breaks += sheet.commit(hull, ev, pose, nu, t).breaks;
    sheet.take_breaks();
  }
  const long repeated = sheet.profile().repeated_searches;
  INFO("breaks " << breaks << ", contact nodes " << contacts << ", repeated " << repeated << " of "
                 << sheet.profile().evaluations);
  CHECK(different == 0);
  CHECK(breaks > 50);
  CHECK(contacts > 5000);
  // the small moves repeat (the trials, and the step's last search at its
  // pose again); the first search of a step, 5 cm on, and the large moves
  // test again
  CHECK(repeated > compared / 4);
  CHECK(repeated < sheet.profile().evaluations - 800);
}

TEST_CASE("the chunked broadphase returns every segment whose box meets the query", "[edge][fast]") {
  IceEdge e(Vec2(0, -50), Vec2(0, 50), 0.1);
  e.refine(Box2{Vec2(-1, -40), Vec2(1, 40)});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  // random edits: inserts (chunks split), erases, moves
  for (int k = 0; k < 4000; ++k) {
    std::vector<IceEdge::NodeId> ids;
    for (IceEdge::NodeId id = e.head(); id != IceEdge::kNone; id = e.next(id)) ids.push_back(id);
    const IceEdge::NodeId id = ids[1 + static_cast<std::size_t>(u(rng) * static_cast<double>(ids.size() - 2))];
    const double r = u(rng);
    if (r < 0.5) e.insert_after(id, 0.5 * (e.position(id) + e.position(e.next(id))) + Vec2(0.05 * u(rng), 0));
    else if (r < 0.8 && ids.size() > 10) e.erase(id);
    else e.move(id, e.position(id) + Vec2(0.1 * (u(rng) - 0.5), 0.1 * (u(rng) - 0.5)));
    if (k % 50 == 0) e.release_freed();
  }
  e.release_freed();
  long checked = 0, wrong = 0;
  for (int q = 0; q < 200; ++q) {
    const Vec2 c(4 * (u(rng) - 0.5), 90 * (u(rng) - 0.5));
    Box2 box;
    box.expand(c);
    box.inflate(0.5 + 3 * u(rng));
    std::vector<IceEdge::NodeId> got;
    e.query_segments(box, got);
    std::sort(got.begin(), got.end());
    for (IceEdge::NodeId id = e.head(); e.next(id) != IceEdge::kNone; id = e.next(id)) {
      Box2 s;
      s.expand(e.position(id));
      s.expand(e.position(e.next(id)));
      const bool meets = s.overlaps(box);
      const bool found = std::binary_search(got.begin(), got.end(), id);
      ++checked;
      if (meets && !found) ++wrong;   // conservative: more may come back, never fewer
    }
  }
  CHECK(checked > 100000);
  CHECK(wrong == 0);
  CHECK(e.index_leaves() < e.node_count() / 8);
  CHECK(e.index_depth() < 30);
}

TEST_CASE("order keys are the ids the pool hands out while nothing is forgotten", "[edge][keys]") {
  IceEdge e(Vec2(0, -20), Vec2(0, 20), 0.1);
  e.refine(Box2{Vec2(-1, -10), Vec2(1, 10)});
  std::vector<IceEdge::NodeId> ids;
  for (IceEdge::NodeId id = e.head(); id != IceEdge::kNone; id = e.next(id)) ids.push_back(id);
  for (std::size_t i = 5; i < 60; i += 3) e.erase(ids[i]);
  e.release_freed();
  for (int k = 0; k < 30; ++k) e.insert_after(ids[100], Vec2(0.01 * k, 0));
  for (IceEdge::NodeId id = e.head(); id != IceEdge::kNone; id = e.next(id))
    CHECK(e.key(id) == id);
}

TEST_CASE("forgetting far ice simplifies only the far runs and keeps the order of the rest",
          "[edge][forget]") {
  // a zig-zag line along x: far from x = 0 it is simplified, near it is kept
  std::vector<Vec2> p;
  for (int i = 0; i <= 4000; ++i) p.emplace_back(0.1 * i - 200.0, (i % 2) ? 0.02 : -0.02);
  IceEdge e(p, 0.1);
  const std::vector<Vec2> before = e.polyline();
  std::vector<std::uint64_t> near_keys;
  for (IceEdge::NodeId id = e.head(); id != IceEdge::kNone; id = e.next(id))
    if (std::abs(e.position(id).x()) <= 50) near_keys.push_back(e.key(id));
  const std::size_t removed = e.forget_far(Vec2(0, 0), 50.0, 0.5);
  CHECK(removed > 2500);
  // the near nodes, their order and keys unchanged
  std::vector<std::uint64_t> after_keys;
  for (IceEdge::NodeId id = e.head(); id != IceEdge::kNone; id = e.next(id))
    if (std::abs(e.position(id).x()) <= 50) after_keys.push_back(e.key(id));
  CHECK(after_keys == near_keys);
  // the ends stay, every original point lies within the tolerance of the new line
  const std::vector<Vec2> now = e.polyline();
  CHECK(now.front() == before.front());
  CHECK(now.back() == before.back());
  double worst = 0;
  for (const Vec2& q : before) {
    double best = 1e300;
    for (std::size_t i = 0; i + 1 < now.size(); ++i) {
      const Vec2 ab = now[i + 1] - now[i];
      const double t = std::clamp((q - now[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (q - now[i] - t * ab).norm());
    }
    worst = std::max(worst, best);
  }
  CHECK(worst <= 0.5);
  // freed ids are reused, keys continue after the largest ever handed out
  e.release_freed();
  const IceEdge::NodeId n = e.insert_after(e.head(), Vec2(-199.95, 1));
  CHECK(n < 4001);
  CHECK(e.key(n) == 4001);
}

TEST_CASE("the contact cache's reused key order and the chords' kept sector width give the plain answers",
          "[contacts][fast]") {
  // random trial poses around a wavering course, each step's trials
  // repeated (the same nodes in the same edge: the last key order is
  // taken) and jittered (nodes come and go), random velocities (the chords'
  // radius changes: the walks' ends are kept or found again), commits with
  // breaks and clearing in between (the edge changes: sorted again)
  const Hull hull = test::tor_viking_like_hull();
  IceSheet sheet = sheet_ahead(hull, 0.6, -15);
  ContactCache cache;
  LoadsMemo memo;
  ContactSet fast;
  IceLoads fast_loads;
  std::mt19937_64 rng(2012);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  long compared = 0, different = 0, different_loads = 0, contacts = 0;
  std::size_t breaks = 0;
  const double dt = 0.01;
  for (int k = 1; k <= 800; ++k) {
    const double t = k * dt;
    const Pose2 pose{6.0 * t, 0.5 * std::sin(0.4 * t), 0.03 * std::sin(0.25 * t)};
    sheet.prepare(hull, pose, 2.0);
    cache.follow(sheet.edge(), hull);
    const int trials = 1 + static_cast<int>(rng() % 5);
    Pose2 trial = pose;
    for (int it = 0; it < trials; ++it) {
      if (rng() % 3 != 0)   // else the last trial again
        trial = Pose2{pose.x + 1e-3 * jitter(rng), pose.y + 1e-3 * jitter(rng), pose.psi + 1e-5 * jitter(rng)};
      const Twist2 nu{6.0 + 2.0 * jitter(rng), 0.3 * jitter(rng), 0.01 * jitter(rng)};
      find_contacts(sheet.edge(), hull, trial, cache, fast);
      const ContactSet plain = find_contacts(sheet.edge(), hull, trial);
      ++compared;
      if (!same_contacts(fast, plain)) ++different;
      evaluate_icebreaking(sheet.model(), hull, sheet.edge(), fast, trial, nu, sheet.drift_E, fast_loads, &memo);
      IceLoads plain_loads;
      evaluate_icebreaking(sheet.model(), hull, sheet.edge(), plain, trial, nu, sheet.drift_E, plain_loads);
      if (!same_loads(fast_loads, plain_loads)) ++different_loads;
      contacts += static_cast<long>(plain.nodes_in_contact());
    }
    const Twist2 nu{6.0, 0.2 * std::cos(0.4 * t), 0.0075 * std::cos(0.25 * t)};
    const IceEvaluation ev = sheet.evaluate(hull, pose, nu);
    breaks += sheet.commit(hull, ev, pose, nu, t).breaks;
    sheet.take_breaks();
    cache.follow(sheet.edge(), hull);
  }
  INFO("compared " << compared << ", breaks " << breaks << ", contact nodes " << contacts
                   << ", key orders reused " << cache.reordered());
  CHECK(different == 0);
  CHECK(different_loads == 0);
  CHECK(breaks > 50);
  CHECK(contacts > 10000);
  CHECK(cache.reordered() > compared / 4);      // the last order was taken often
}

TEST_CASE("the sheet's commit through the evaluations' memos edits the edge as the plain commit does",
          "[breaking][fast]") {
  const Hull hull = test::tor_viking_like_hull();
  IceSheet sheet = sheet_ahead(hull, 0.5, 10);
  // a wavering course with a few evaluations per step (the memos warm up
  // at poses near the commit's), committed by the sheet (CommitMemos) and,
  // on a copy of the edge, by the plain commit_step
  const double dt = 0.01;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-2e-3, 2e-3);
  std::size_t breaks = 0, cleared = 0, tested = 0;
  long different = 0;
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * dt;
    const Pose2 pose = wavering_pose(t);
    const Twist2 nu = wavering_twist(t);
    sheet.prepare(hull, pose, 2.0);
    for (int it = 0; it < 2; ++it)
      sheet.evaluate(hull, Pose2{pose.x + jitter(rng), pose.y + jitter(rng), pose.psi}, nu);
    const IceEvaluation ev = sheet.evaluate(hull, pose, nu);
    tested += ev.contacts.nodes_in_contact();   // (each tested by the clearing)
    IceEdge plain = sheet.edge();   // (a copy keeps the node ids)
    const CommitStats a = sheet.commit(hull, ev, pose, nu, t);
    const CommitStats b = commit_step(plain, hull, ev.contacts, ev.loads, pose, nu, t, nullptr, sheet.drift_E);
    sheet.take_breaks();
    breaks += a.breaks;
    cleared += a.cleared_nodes;
    if (a.breaks != b.breaks || a.cleared_nodes != b.cleared_nodes || a.area_removed != b.area_removed ||
        sheet.edge().polyline() != plain.polyline())
      ++different;
  }
  INFO("breaks " << breaks << ", cleared " << cleared << ", zone nodes " << tested);
  CHECK(different == 0);
  CHECK(breaks > 50);
  CHECK(cleared > 0);
  CHECK(tested > 10000);
}

TEST_CASE("the broadphase finds every segment right after edits, before the grown boxes are flushed",
          "[edge][fast]") {
  IceEdge e(Vec2(0, -50), Vec2(0, 50), 0.1);
  e.refine(Box2{Vec2(-1, -40), Vec2(1, 40)});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  long checked = 0, wrong = 0;
  for (int k = 0; k < 3000; ++k) {
    std::vector<IceEdge::NodeId> ids;
    for (IceEdge::NodeId id = e.head(); id != IceEdge::kNone; id = e.next(id)) ids.push_back(id);
    // a burst of edits that push segments outwards (boxes grow), then a query
    for (int m = 0; m < 5; ++m) {
      const IceEdge::NodeId id = ids[1 + static_cast<std::size_t>(u(rng) * static_cast<double>(ids.size() - 3))];
      if (!e.alive(id) || e.next(id) == IceEdge::kNone || e.next(id) == e.tail()) continue;
      const double r = u(rng);
      const Vec2 out(2.0 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5));
      if (r < 0.5) e.insert_after(id, 0.5 * (e.position(id) + e.position(e.next(id))) + out);
      else if (r < 0.7 && ids.size() > 10) e.erase(id);
      else e.move(id, e.position(id) + out);
    }
    if (k % 40 == 0) e.release_freed();
    const Vec2 c(4 * (u(rng) - 0.5), 90 * (u(rng) - 0.5));
    Box2 box;
    box.expand(c);
    box.inflate(0.2 + 2 * u(rng));
    std::vector<IceEdge::NodeId> got;
    e.query_segments(box, got);
    std::sort(got.begin(), got.end());
    for (IceEdge::NodeId id = e.head(); e.next(id) != IceEdge::kNone; id = e.next(id)) {
      Box2 s;
      s.expand(e.position(id));
      s.expand(e.position(e.next(id)));
      if (!s.overlaps(box)) continue;
      ++checked;
      if (!std::binary_search(got.begin(), got.end(), id)) ++wrong;
    }
  }
  CHECK(checked > 10000);
  CHECK(wrong == 0);
}
