// The icebreaking loads of the contact zones (MODEL.md §4.3-4.10): contact
// area (Eq. 3-4), crushing force (Eq. 5-9), opening angle and failure load
// (Eq. 10).  The zones themselves come from contacts.cpp.  See the design
// note in icebreaking.hpp.
#include "levelice/ice/icebreaking.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace levelice {

IceModel IceModel::make(const IceProperties& ice, const WaterProperties& water, std::uint64_t seed) {
  IceModel m;
  m.ice = ice;
  m.water = water;
  m.char_length = characteristic_length(ice, water);
  m.conditions = IceConditions(ice.variability, seed);
  return m;
}

// -- contact area -------------------------------------------------------------

double contact_area_triangle(double lc, double lh, double phi, double h) {
  if (lc <= 0 || lh <= 0) return 0;
  if (lc * std::tan(phi) <= h) return 0.5 * lc * lh / std::cos(phi);          // Eq. 3
  return 0.5 * (lh + lh * (lc - h / std::tan(phi)) / lc) * h / std::sin(phi);  // Eq. 4
}

namespace {
// contact_area_linear with sin phi and cos phi given.  The slope length in
// contact at depth d is cap min(d / d*, 1), cap = h / sin phi the slope
// length of the full thickness and d* = max(h cos phi / sin phi, ramp) the
// depth where it is reached: Eq. 3 (d / cos phi) below d*, Eq. 4's cap
// above.  `ramp` (IceProperties::min_ramp_depth) matters only where
// h cot phi < ramp, on (near-)vertical hull (MODEL.md section 12,
// decision 21).  (Inlined into the integration's pieces.)
[[gnu::always_inline]] inline double area_linear(double d0, double d1, double len, double s, double c, double h, double ramp) {
  if (len <= 0) return 0;
  d0 = std::max(d0, 0.0);
  d1 = std::max(d1, 0.0);
  const double cap = h / s;                        // slope length of the full thickness
  const double dstar = std::max(h * c / s, ramp);  // depth where the contact reaches it
  const double lo = std::min(d0, d1), hi = std::max(d0, d1);
  if (lo >= dstar) return len * cap;
  if (hi <= dstar) return len * cap * 0.5 * (d0 + d1) / dstar;
  const double below = (dstar - lo) / (hi - lo);   // fraction of the piece with d < d*
  return len * cap * (below * 0.5 * (lo + dstar) / dstar + (1 - below));
}
}  // namespace

double contact_area_linear(double d0, double d1, double len, double phi, double h, double ramp) {
  return area_linear(d0, d1, len, std::sin(phi), std::cos(phi), h, ramp);
}

// -- evaluation -----------------------------------------------------------------

namespace {

// (No default member initializers: ZoneAccumulator's fixed entries are not
// built for every evaluation; an entry is set whole when a segment is first
// touched, by start().)
struct SegmentAccumulator {
  std::size_t segment;
  double area, area_s, depth, s_lo, s_hi;
  static SegmentAccumulator start(std::size_t j) { return {j, 0, 0, 0, 1e300, -1e300}; }
};

// The segments a zone touches, in the order first touched (a few: kept on
// the stack, more spill into a vector).
struct ZoneAccumulator {
  static constexpr std::size_t kFixed = 48;
  std::array<SegmentAccumulator, kFixed> fixed;
  std::size_t n = 0;
  std::size_t last = 0;   // the fixed entry found last (consecutive pieces share segments)
  std::vector<SegmentAccumulator> extra;
  void clear() { n = 0; last = 0; extra.clear(); }
  SegmentAccumulator& at(std::size_t j) {
    if (last < n && fixed[last].segment == j) return fixed[last];   // (segments are distinct)
    for (std::size_t i = 0; i < n; ++i)
      if (fixed[i].segment == j) { last = i; return fixed[i]; }
    for (auto& a : extra)
      if (a.segment == j) return a;
    if (n < kFixed) { fixed[n] = SegmentAccumulator::start(j); last = n; return fixed[n++]; }
    extra.push_back(SegmentAccumulator::start(j));
    return extra.back();
  }
  template <class F> void for_each(F&& f) const {
    for (std::size_t i = 0; i < n; ++i) f(fixed[i]);
    for (const auto& a : extra) f(a);
  }
};

// Adds the piece q0 -> q1 of the region's boundary to segment j's integral.
// The contact region lies to the left of the ice edge (intact ice on its
// left) and inside the hull, so along a well-ordered path s decreases: the
// signed contribution -(s1 - s0) * mean(slope length in contact) is
// positive, and a path folding back in s subtracts what it added.
struct AreaLaw { double h, ramp; };

// (Inlined into the zone's loop and integrate_split's one-segment case, the
// common ones; integrate_piece calls it out of line for the rest.)
// The piece's part past its ends' s (along segment j's t from its start)
// and depth d (max(0, -(q - a) . n)): the zone's loop has them already.
[[gnu::always_inline]] inline void accumulate_piece(const Hull& hull, const AreaLaw& law, double s0, double d0,
                                                    double s1, double d1, std::size_t j, ZoneAccumulator& za) {
  const HullSegment& sg = hull.segment(j);
  const double area = (s0 - s1) * area_linear(d0, d1, 1.0, sg.sin_phi, sg.cos_phi, law.h, law.ramp);
  SegmentAccumulator& a = za.at(j);
  a.area += area;
  a.area_s += area * 0.5 * (s0 + s1);
  // (std::max({x, y, z}) and std::min as two-argument calls: the same
  // comparisons in the same order, the first extreme element kept; the
  // initializer list's max_element compiled to a loop)
  a.depth = std::max(std::max(a.depth, d0), d1);
  a.s_lo = std::min(std::min(a.s_lo, s0), s1);
  a.s_hi = std::max(std::max(a.s_hi, s0), s1);
}

[[gnu::always_inline]] inline void integrate_piece_inline(const Hull& hull, const AreaLaw& law, const Vec2& q0,
                                                          const Vec2& q1, std::size_t j, ZoneAccumulator& za) {
  const HullSegment& sg = hull.segment(j);
  const double s0 = (q0 - sg.a).dot(sg.t), s1 = (q1 - sg.a).dot(sg.t);
  const double d0 = std::max(0.0, -(q0 - sg.a).dot(sg.n));
  const double d1 = std::max(0.0, -(q1 - sg.a).dot(sg.n));
  accumulate_piece(hull, law, s0, d0, s1, d1, j, za);
}

[[gnu::noinline]] void integrate_piece(const Hull& hull, const AreaLaw& law, const Vec2& q0, const Vec2& q1,
                                       std::size_t j, ZoneAccumulator& za) {
  integrate_piece_inline(hull, law, q0, q1, j, za);
}

// s along segment j and depth (max(0, -(q - a) . n)) of the point q: the
// expressions of integrate_piece_inline (the same values)
inline void on_segment(const Hull& hull, const Vec2& q, std::size_t j, double& s, double& d) {
  const HullSegment& sg = hull.segment(j);
  s = (q - sg.a).dot(sg.t);
  d = std::max(0.0, -(q - sg.a).dot(sg.n));
}

// integrate_split's common case: the piece q0 -> q1 (s0, d0 of q0 on j0;
// s1, d1 of q1 on j1) crosses the bisector of the node P that neighbouring
// segments j0 and j1 share, at m: j0 gets q0 -> m -> P, j1 P -> m -> q1,
// each point's s and depth on a segment computed once.  False (nothing
// added) when j0 and j1 are not neighbours or the piece misses the bisector.
bool split_at_bisector(const Hull& hull, const AreaLaw& law, const Vec2& q0, double s0, double d0,
                       const Vec2& q1, double s1, double d1, std::size_t j0, std::size_t j1,
                       ZoneAccumulator& za) {
  const std::size_t n = hull.size();
  std::size_t shared = n;  // node between adjacent segments
  if (j1 == (j0 + 1) % n) shared = j1;
  else if (j0 == (j1 + 1) % n) shared = j0;
  if (shared == n) return false;
  const Vec2& p = hull.node(shared);
  const Vec2& bis = hull.bisector(shared);
  const Vec2 dq = q1 - q0;
  const double den = cross(bis, dq);
  if (!(std::abs(den) > 1e-300)) return false;
  const double t = cross(bis, p - q0) / den;
  if (!(t >= 0 && t <= 1)) return false;
  const Vec2 m = q0 + t * dq;
  double sm, dm, sp, dp;
  on_segment(hull, m, j0, sm, dm);
  on_segment(hull, p, j0, sp, dp);
  accumulate_piece(hull, law, s0, d0, sm, dm, j0, za);   // q0 -> m
  accumulate_piece(hull, law, sm, dm, sp, dp, j0, za);   // m -> P
  on_segment(hull, p, j1, sp, dp);
  on_segment(hull, m, j1, sm, dm);
  accumulate_piece(hull, law, sp, dp, sm, dm, j1, za);   // P -> m
  accumulate_piece(hull, law, sm, dm, s1, d1, j1, za);   // m -> q1
  return true;
}

void integrate_split_rest(const Hull& hull, const AreaLaw& law, const Vec2& q0, const Vec2& q1, std::size_t j0,
                          std::size_t j1, int depth, ZoneAccumulator& za);

// Splits the piece q0 -> q1 between the nearest-segment regions of the hull
// at the node bisectors.  Where the path crosses the bisector of hull node P
// at m, each side's region is closed along the bisector: m -> P for the
// segment the path leaves, P -> m for the one it enters.  A symmetric
// penetration of a sharp stem therefore splits exactly in two halves
// (MODEL.md §10.5).
// j0, j1: the nearest segments of q0 and q1 (Hull::nearest_segment).
void integrate_split(const Hull& hull, const AreaLaw& law, const Vec2& q0, const Vec2& q1, std::size_t j0,
                     std::size_t j1, int depth, ZoneAccumulator& za) {
  if (j0 == j1) { integrate_piece_inline(hull, law, q0, q1, j0, za); return; }
  double s0, d0, s1, d1;
  on_segment(hull, q0, j0, s0, d0);
  on_segment(hull, q1, j1, s1, d1);
  if (!split_at_bisector(hull, law, q0, s0, d0, q1, s1, d1, j0, j1, za))
    integrate_split_rest(hull, law, q0, q1, j0, j1, depth, za);
}

// integrate_split past its first two cases (the same segment, the
// neighbours' bisector): halves the piece, or closes it by a fan
void integrate_split_rest(const Hull& hull, const AreaLaw& law, const Vec2& q0, const Vec2& q1, std::size_t j0,
                          std::size_t j1, int depth, ZoneAccumulator& za) {
  const std::size_t n = hull.size();
  if (depth < 6) {
    const Vec2 m = 0.5 * (q0 + q1);
    const std::size_t jm = hull.nearest_segment(m);
    integrate_split(hull, law, q0, m, j0, jm, depth + 1, za);
    integrate_split(hull, law, m, q1, jm, j1, depth + 1, za);
    return;
  }
  // No bisector crossing found at the finest split: q0 and q1 lie in the
  // regions of segments that are not neighbours (behind a sharp corner, past
  // the point where the bisectors of neighbouring nodes meet, the regions of
  // the corner's short segments end), or in neighbours whose shared bisector
  // the piece does not cross.  Close the piece through the nodes in between
  // by a fan from m, where the piece meets the boundary between j0's and
  // j1's regions (equal distance to the two segments, by bisection, so a
  // symmetric bite stays symmetric): j0 gets q0 -> m -> its node towards j1,
  // each segment between gets the triangle from m to its two nodes, j1 gets
  // its node -> m -> q1, the short way round the waterline (MODEL.md section
  // 12, decision 2).  Without the fan the piece went to one segment unclosed
  // and the corner segments' share was lost.
  const auto distance = [&](const Vec2& p, std::size_t j) {
    const HullSegment& sg = hull.segment(j);
    const double s = std::clamp((p - sg.a).dot(sg.t), 0.0, sg.length);
    return (p - (sg.a + s * sg.t)).norm();
  };
  double lo = 0, hi = 1;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    const Vec2 p = q0 + mid * (q1 - q0);
    (distance(p, j0) <= distance(p, j1) ? lo : hi) = mid;
  }
  const Vec2 m = q0 + 0.5 * (lo + hi) * (q1 - q0);
  // The short way is the one with less waterline between the two segments
  // (not fewer segments: nodes are dense at a stem).
  const std::size_t forward = (j1 + n - j0) % n;  // segments from j0 to j1 walking +index
  const double P = hull.perimeter();
  const auto arc_between = [&](std::size_t from_node, std::size_t to_node) {
    const double d = hull.arc_start(to_node) - hull.arc_start(from_node);
    return d < 0 ? d + P : d;
  };
  const double arc_forward = arc_between((j0 + 1) % n, j1);    // nodes j0+1 ... j1
  const double arc_backward = arc_between((j1 + 1) % n, j0);   // nodes j1+1 ... j0
  integrate_piece(hull, law, q0, m, j0, za);
  if (arc_backward <= arc_forward) {  // walking -index: j0's first node, then down to j1's second
    integrate_piece(hull, law, m, hull.node(j0), j0, za);
    for (std::size_t k = 1; k < n - forward; ++k) {
      const std::size_t i = (j0 + n - k) % n;
      integrate_piece(hull, law, hull.node((i + 1) % n), m, i, za);
      integrate_piece(hull, law, m, hull.node(i), i, za);
    }
    integrate_piece(hull, law, hull.node((j1 + 1) % n), m, j1, za);
  } else {  // walking +index: j0's second node, then up to j1's first
    integrate_piece(hull, law, m, hull.node((j0 + 1) % n), j0, za);
    for (std::size_t k = 1; k < forward; ++k) {
      const std::size_t i = (j0 + k) % n;
      integrate_piece(hull, law, hull.node(i), m, i, za);
      integrate_piece(hull, law, m, hull.node((i + 1) % n), i, za);
    }
    integrate_piece(hull, law, hull.node(j1), m, j1, za);
  }
  integrate_piece(hull, law, m, q1, j1, za);
}

// j: the segment nearest to p_B
double normal_velocity_at(const Hull& hull, const Vec2& p_B, std::size_t j, const Twist2& nu,
                          const Vec2& v_ice_B) {
  const HullSegment& s = hull.segment(j);
  return (nu.point_velocity(p_B) - v_ice_B).dot(s.n);
}

}  // namespace

namespace {
// The point of a polyline that halves its length (its first point when it
// has no length).
Vec2 path_middle(const std::vector<Vec2>& path) {
  double total = 0;
  for (std::size_t k = 1; k < path.size(); ++k) total += (path[k] - path[k - 1]).norm();
  double left = 0.5 * total;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double piece = (path[k] - path[k - 1]).norm();
    if (piece >= left && piece > 0) return path[k - 1] + (left / piece) * (path[k] - path[k - 1]);
    left -= piece;
  }
  return path.empty() ? Vec2(0, 0) : path.back();
}

// The edge points the chords of the opening angle end at: walking from
// `centre` backwards and forwards, the first node at distance >= radius (or
// the edge's end), at most max_nodes each way (MODEL.md section 12, decision 5).
std::pair<Vec2, Vec2> chord_ends(const IceEdge& edge, IceEdge::NodeId centre, double radius,
                                 std::size_t max_nodes) {
  const Vec2 c = edge.position(centre);
  auto walk = [&](bool forward) {
    IceEdge::NodeId k = centre;
    for (std::size_t i = 0; i < max_nodes; ++i) {
      const IceEdge::NodeId nx = forward ? edge.next(k) : edge.prev(k);
      if (nx == IceEdge::kNone) break;
      k = nx;
      if ((edge.position(k) - c).squaredNorm() >= radius * radius) break;
    }
    return edge.position(k);
  };
  return {walk(false), walk(true)};
}

// chord_ends through a memo (LoadsMemo::Chords): the same end points.
std::pair<Vec2, Vec2> chord_ends(const IceEdge& edge, IceEdge::NodeId centre, double radius,
                                 std::size_t max_nodes, LoadsMemo::Chords& m) {
  if (m.edge != edge.uid() || m.edits != edge.edit_count() || m.centre != centre || m.max_nodes != max_nodes) {
    m = LoadsMemo::Chords{};
    m.edge = edge.uid();
    m.edits = edge.edit_count();
    m.centre = centre;
    m.max_nodes = max_nodes;
  } else {
    const double r2 = radius * radius;
    const LoadsMemo::Walk& b = m.walk[0];
    const LoadsMemo::Walk& f = m.walk[1];
    if (b.end != IceEdge::kNone && f.end != IceEdge::kNone && b.passed < r2 && f.passed < r2 &&
        (!b.by_radius || b.at >= r2) && (!f.by_radius || f.at >= r2))
      return {edge.position(b.end), edge.position(f.end)};
  }
  // chord_ends' walks, remembering what a walk at another radius needs
  // (the ends may change: the sector's width is found again)
  m.has_width = false;
  const Vec2 c = edge.position(centre);
  auto walk = [&](bool forward) {
    LoadsMemo::Walk& w = m.walk[forward ? 1 : 0];
    IceEdge::NodeId k = centre;
    double passed = -std::numeric_limits<double>::infinity(), at = passed;
    bool by_radius = false;
    for (std::size_t i = 0; i < max_nodes; ++i) {
      const IceEdge::NodeId nx = forward ? edge.next(k) : edge.prev(k);
      if (nx == IceEdge::kNone) break;
      passed = std::max(passed, at);   // (the centre's -inf: not compared)
      k = nx;
      at = (edge.position(k) - c).squaredNorm();
      if (at >= radius * radius) { by_radius = true; break; }
    }
    w = LoadsMemo::Walk{k, passed, at, by_radius};
    return edge.position(k);
  };
  const Vec2 back = walk(false);
  return {back, walk(true)};
}
}  // namespace

double opening_angle(const IceEdge& edge, IceEdge::NodeId centre, double radius,
                     std::size_t max_nodes) {
  const Vec2 c = edge.position(centre);
  const auto [back, fwd] = chord_ends(edge, centre, radius, max_nodes);
  const Vec2 u = back - c, w = fwd - c;
  double theta = std::atan2(cross(w, u), w.dot(u));
  if (theta < 0) theta += 2 * std::numbers::pi;
  return theta;
}

namespace {
// sector_in_front in two parts: the sector's width, which depends on the
// chords alone (the same between evaluations while the chords' ends are:
// LoadsMemo::Chords keeps it), and its part in front
double sector_width(const Vec2& forward, const Vec2& backward) {
  // the ice sector runs counter-clockwise from the forward chord to the
  // backward one (intact ice lies on the left of the edge's direction)
  double width = std::atan2(cross(forward, backward), forward.dot(backward));
  if (width < 0) width += 2 * std::numbers::pi;
  return width;
}

double sector_part_in_front(const Vec2& forward, double width, const Vec2& front) {
  constexpr double pi = std::numbers::pi;
  const double start = std::atan2(cross(front, forward), front.dot(forward));   // (-pi, pi]
  // overlap of [start, start + width] with [-pi/2, pi/2] + 2 pi k (k = -1,
  // [-5 pi/2, -3 pi/2], lies below start >= -pi: it never overlaps, and its
  // test is left out)
  double overlap = 0;
  for (int k = 0; k <= 1; ++k) {
    const double lo = std::max(start, -0.5 * pi + 2 * pi * k);
    const double hi = std::min(start + width, 0.5 * pi + 2 * pi * k);
    if (hi > lo) overlap += hi - lo;
  }
  return std::min(overlap, pi);
}
}  // namespace

double sector_in_front(const Vec2& forward, const Vec2& backward, const Vec2& front) {
  return sector_part_in_front(forward, sector_width(forward, backward), front);
}

double opening_angle_in_front(const IceEdge& edge, IceEdge::NodeId centre, double radius,
                              const Vec2& front_E, std::size_t max_nodes) {
  const Vec2 c = edge.position(centre);
  const auto [back, fwd] = chord_ends(edge, centre, radius, max_nodes);
  return sector_in_front(fwd - c, back - c, front_E);
}

IceLoads evaluate_icebreaking(const IceModel& model, const Hull& hull, const IceEdge& edge,
                              const ContactSet& contacts, const Pose2& pose, const Twist2& nu,
                              const Vec2& ice_velocity_E) {
  IceLoads out;
  evaluate_icebreaking(model, hull, edge, contacts, pose, nu, ice_velocity_E, out);
  return out;
}

void evaluate_icebreaking(const IceModel& model, const Hull& hull, const IceEdge& edge,
                          const ContactSet& contacts, const Pose2& pose, const Twist2& nu,
                          const Vec2& ice_velocity_E, IceLoads& out) {
  evaluate_icebreaking(model, hull, edge, contacts, pose, nu, ice_velocity_E, out, nullptr);
}

void evaluate_icebreaking(const IceModel& model, const Hull& hull, const IceEdge& edge,
                          const ContactSet& contacts, const Pose2& pose, const Twist2& nu,
                          const Vec2& ice_velocity_E, IceLoads& out, LoadsMemo* memo) {
  if (memo) {
    if (memo->nodes.size() < edge.pool_size()) memo->nodes.resize(edge.pool_size());
    if (memo->ends.size() < 2 * contacts.zones.size()) memo->ends.resize(2 * contacts.zones.size());
  }
  // Hull::nearest_segment, through the memo of node `id` (kNone: of the
  // zone's crossing `end`) when there is one: the same answer
  // (the memos' arrays, fixed from here on, in locals: not reloaded after
  // every call)
  Hull::NearestMemo* const node_memos = memo ? memo->nodes.data() : nullptr;
  const std::size_t n_node_memos = memo ? memo->nodes.size() : 0;
  Hull::NearestMemo* const end_memos = memo ? memo->ends.data() : nullptr;
  auto nearest = [&](const Vec2& p_B, IceEdge::NodeId id, std::size_t end) {
    if (!memo) return hull.nearest_segment(p_B);
    if (id != IceEdge::kNone && id < n_node_memos) return hull.nearest_segment(p_B, node_memos[id]);
    return hull.nearest_segment(p_B, end_memos[end]);
  };
  const IceProperties& mean_ice = model.ice;
  const bool uniform = model.conditions.uniform();
  // varying ice: the means with a zone's local thickness and strengths
  // (its other fields are the means'; copied once an evaluation)
  IceProperties varied_ice;
  if (!uniform) varied_ice = mean_ice;
  // (the heading's cosine and sine once an evaluation: PoseFrame's
  // arithmetic is Pose2's term for term, the same bits; Pose2's rotations
  // took a sincos each, one a zone)
  const PoseFrame fr(pose);
  const Vec2 v_ice_B = fr.rotate_to_body(ice_velocity_E);
  out.tau = Vec3::Zero();
  out.area = 0;
  out.zones.resize(contacts.zones.size());
  ZoneAccumulator za;
  // the signed step between two arc lengths along the waterline
  // (counter-clockwise from node 0; a point's arc is worked out in the
  // zone's loop)
  const double perimeter = hull.perimeter();
  auto arc_step = [&](double from, double to) {
    // fmod(x, P) is x itself for |x| < P (exactly): called only beyond
    double d = to - from;
    if (!(std::abs(d) < perimeter)) d = std::fmod(d, perimeter);
    if (d > perimeter / 2) d -= perimeter;
    if (d <= -perimeter / 2) d += perimeter;
    return d;
  };
  for (std::size_t kz = 0; kz < contacts.zones.size(); ++kz) {
    const ContactZone& zone = contacts.zones[kz];
    // a fresh ZoneLoad that keeps its segments' buffer
    ZoneLoad& zl = out.zones[kz];
    {
      std::vector<SegmentLoad> buffer = std::move(zl.segments);
      buffer.clear();
      zl = ZoneLoad{};
      zl.segments = std::move(buffer);
    }
    za.clear();
    // local ice at the middle of the zone's contact path (MODEL.md section
    // 12, decision 23): the means in uniform ice.  The point halves the
    // path's length, so it moves continuously as nodes enter and leave the
    // zone (a node enters at the waterline, where the path's crossing was);
    // the middle node jumped by a node spacing instead, and with it the
    // crushing force by the field's change over that spacing.
    const IceEdge::NodeId centre = zone.nodes[zone.nodes.size() / 2];
    // (the means themselves in uniform ice: not copied for every zone)
    double char_length = model.char_length;
    if (!uniform) {
      const LocalIce local = model.conditions.at(fr.to_earth(path_middle(zone.path_B)));
      varied_ice.thickness = mean_ice.thickness * local.thickness;
      varied_ice.flexural_strength = mean_ice.flexural_strength * local.flexural_strength;
      varied_ice.crushing_strength = mean_ice.crushing_strength * local.crushing_strength;
      char_length *= std::pow(local.thickness, 0.75);   // Eq. 2: l ~ h^(3/4)
    }
    const IceProperties& ice = uniform ? mean_ice : varied_ice;
    zl.thickness = ice.thickness;
    const AreaLaw law{ice.thickness, ice.min_ramp_depth};
    // The path runs with s decreasing along the waterline.  Where crushed
    // ice was cleared node by node it can step back (a fold), and a fold
    // subtracts the area it covers: enough of them and a zone pressing
    // into ice too thick to break has no area at all, and the hull slides
    // through the sheet.  So points that step back along the waterline
    // (from the last point kept) are left out of the integral (MODEL.md
    // section 12, decision 7).
    // the node at path point k (kNone: a crossing), for the memo: the path
    // is the entry crossing (when the edge goes on before the first node),
    // the nodes, the exit crossing
    const std::size_t first_node =
        !zone.nodes.empty() && edge.prev(zone.nodes.front()) != IceEdge::kNone ? 1 : 0;
    // (the zone's arrays in locals: not reloaded after every call)
    const IceEdge::NodeId* const znodes = zone.nodes.data();
    const std::size_t n_znodes = zone.nodes.size();
    const Vec2* const path = zone.path_B.data();
    const std::size_t n_path = zone.path_B.size();
    auto node_at = [&](std::size_t k) {
      return k >= first_node && k - first_node < n_znodes ? znodes[k - first_node] : IceEdge::kNone;
    };
    auto nearest_k = [&](std::size_t k) { return nearest(path[k], node_at(k), 2 * kz + (k == 0 ? 0 : 1)); };
    // Each point's s along its nearest segment j (hull_arc's, before the
    // clamp) and depth d are what integrate_piece_inline computes for a
    // piece on j ending or starting there (the same expressions: the same
    // values), so they are computed once a point and kept for the next
    // piece; hull_arc inlined for that.
    std::size_t j_prev = n_path == 0 ? 0 : nearest_k(0);
    double arc_prev = 0, s_prev = 0, d_prev = 0;
    if (n_path != 0) {
      const HullSegment& sg = hull.segment(j_prev);
      const Vec2 r = path[0] - sg.a;
      s_prev = r.dot(sg.t);
      d_prev = std::max(0.0, -r.dot(sg.n));
      arc_prev = hull.arc_start(j_prev) + std::clamp(s_prev, 0.0, sg.length);
    }
    std::size_t k_prev = 0;
    for (std::size_t k = 1; k < n_path; ++k) {
      const std::size_t j = nearest_k(k);
      const HullSegment& sg = hull.segment(j);
      const Vec2 r = path[k] - sg.a;
      const double s = r.dot(sg.t);
      const double arc = hull.arc_start(j) + std::clamp(s, 0.0, sg.length);   // hull_arc(path[k], j)
      if (k + 1 < n_path && arc_step(arc_prev, arc) > 0) continue;   // steps back
      const double d = std::max(0.0, -r.dot(sg.n));
      if (j == j_prev)   // (integrate_split's first case, without the call)
        accumulate_piece(hull, law, s_prev, d_prev, s, d, j, za);
      else
        if (!split_at_bisector(hull, law, path[k_prev], s_prev, d_prev, path[k], s, d, j_prev, j, za))
          integrate_split_rest(hull, law, path[k_prev], path[k], j_prev, j, 0, za);
      j_prev = j;
      arc_prev = arc;
      k_prev = k;
      s_prev = s;
      d_prev = d;
    }

    Vec2 normal_sum_B(0, 0);   // sum of Fcr n over the zone: where the zone pushes
    // (each segment's load built in a local and appended whole, the zone's
    // sums kept in locals: stores into the vector's memory no longer make
    // the compiler reload the inputs and the sums; the same operations in
    // the same order)
    double zone_area = 0, zone_crushing = 0, zone_vertical = 0, zone_moment = 0;
    Vec2 zone_force_B(0, 0);
    za.for_each([&](const SegmentAccumulator& a) {
      if (a.area <= 0) return;
      const HullSegment& sg = hull.segment(a.segment);
      SegmentLoad sl;
      sl.segment = a.segment;
      sl.area = a.area;
      sl.depth = a.depth;
      sl.length = a.s_hi - a.s_lo;
      sl.point_B = sg.a + (a.area_s / a.area) * sg.t;
      const Vec2 v_rel = nu.point_velocity(sl.point_B) - v_ice_B;
      sl.vn = v_rel.dot(sg.n);
      sl.vt = v_rel.dot(sg.t);
      const double vn1 = sl.vn * sg.cos_phi;                  // sliding speed along the slope
      sl.crushing = ice.crushing_strength * sl.area;          // Eq. 5
      // (below the smoothing speed the magnitude grows with the speed:
      // decision 24)
      const double speed = std::hypot(sl.vt, vn1);
      const double per_speed = std::max(speed, ice.friction_smoothing_speed);
      if (speed > 1e-9) {
        sl.friction_h = ice.friction * sl.crushing * sl.vt / per_speed;   // Eq. 6
        sl.friction_v = ice.friction * sl.crushing * vn1 / per_speed;     // Eq. 7
      }
      sl.horizontal = sl.crushing * sg.sin_phi + sl.friction_v * sg.cos_phi;  // Eq. 8
      sl.vertical = sl.crushing * sg.cos_phi - sl.friction_v * sg.sin_phi;    // Eq. 9
      sl.force_B = -sl.horizontal * sg.n - sl.friction_h * sg.t;
      normal_sum_B += sl.crushing * sg.n;
      zone_area += sl.area;
      zone_crushing += sl.crushing;
      zone_vertical += sl.vertical;
      zone_force_B += sl.force_B;
      zone_moment += cross(sl.point_B, sl.force_B);
      zl.segments.push_back(sl);
    });
    zl.area = zone_area;
    zl.crushing = zone_crushing;
    zl.vertical = zone_vertical;
    zl.force_B = zone_force_B;
    zl.moment = zone_moment;

    // wedge: icebreaking radius at the first and last contact nodes (Eq. 1)
    const Vec2 first_B = fr.to_body(edge.position(zone.nodes.front()));
    const Vec2 last_B = fr.to_body(edge.position(zone.nodes.back()));
    zl.first_E = edge.position(zone.nodes.front());
    zl.last_E = edge.position(zone.nodes.back());
    // and the wedge's random factor (1 in uniform ice)
    zl.radius_factor = uniform ? 1.0 : model.conditions.radius_factor(zl.first_E);
    const std::size_t j_first = nearest(first_B, zone.nodes.front(), 2 * kz);
    const std::size_t j_last = nearest(last_B, zone.nodes.back(), 2 * kz + 1);
    zl.radius_first = zl.radius_factor *
                      icebreaking_radius(ice, char_length, normal_velocity_at(hull, first_B, j_first, nu, v_ice_B));
    zl.radius_last = zl.radius_factor *
                     icebreaking_radius(ice, char_length, normal_velocity_at(hull, last_B, j_last, nu, v_ice_B));
    // opening angle of the intact ice in front of the contact (decision 22):
    // "in front" is the side the zone pushes towards, its crushing-weighted
    // mean hull normal (along the centreline for a symmetric stem impact)
    Vec2 front_B = normal_sum_B;
    if (front_B.squaredNorm() <= 0)
      front_B = hull.segment(nearest(fr.to_body(edge.position(centre)), centre, 2 * kz)).n;
    const Vec2 front_E = fr.rotate_to_earth(front_B.normalized());
    // (opening_angle_in_front, through the memo when there is one)
    const double radius = 0.5 * (zl.radius_first + zl.radius_last);
    if (memo) {
      if (memo->chords.size() < contacts.zones.size()) memo->chords.resize(contacts.zones.size());
      const Vec2 c = edge.position(centre);
      LoadsMemo::Chords& ch = memo->chords[kz];
      const auto [back, fwd] = chord_ends(edge, centre, radius, 100000, ch);
      if (!ch.has_width) {
        ch.width = sector_width(fwd - c, back - c);
        ch.has_width = true;
      }
      zl.opening_angle = sector_part_in_front(fwd - c, ch.width, front_E);
    } else {
      zl.opening_angle = opening_angle_in_front(edge, centre, radius, front_E);
    }
    zl.failure_load = bending_failure_load(ice, zl.opening_angle);   // Eq. 10

    out.tau(0) += zl.force_B.x();
    out.tau(1) += zl.force_B.y();
    out.tau(2) += zl.moment;
    out.area += zl.area;
  }
}

}  // namespace levelice
