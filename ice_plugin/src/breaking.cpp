// Bending failure: wedge removal and crushed-ice clearing (MODEL.md §4.4,
// §4.9).  See the design note in breaking.hpp.
#include "levelice/ice/breaking.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace levelice {
namespace {

constexpr std::size_t kWalkLimit = 20000;   // nodes each way from the zone
constexpr double kClearOffset = 1e-6;       // m outside the waterline

bool inside_convex(const std::vector<Vec2>& poly, const Vec2& p) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i)
    if (cross(poly[(i + 1) % n] - poly[i], p - poly[i]) <= 0) return false;
  return true;
}

void append_arc(std::vector<Vec2>& out, const Vec2& c, double r, double a0, double span,
                double spacing) {
  const int n = std::max(1, static_cast<int>(std::ceil(span * r / spacing)));
  for (int k = 0; k < n; ++k) {
    const double a = a0 + span * k / n;
    out.emplace_back(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  }
}

void append_line(std::vector<Vec2>& out, const Vec2& a, const Vec2& b, double spacing) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
  for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
}

// The exact tests of remove_wedge, narrowed (same answers, fewer edges).
//  - inside(p) == inside_convex(D, p).  D's vertices lie on the boundary of
//    the convex hull S of its two disks (or on its one circle), so D lies in
//    S, and S shrunk by the largest sagitta of D's chords lies in D.  With
//    f(p) = min over lambda of |p - c(lambda)| - r(lambda) (centre and radius
//    interpolated between the disks: S is the union of those disks), a point
//    with f > 1e-6 is outside D by more than 1e-6 m, one with
//    f < -(sagitta + 1e-6) inside D by more than 1e-6 m: every edge test
//    gives the same sign there, far beyond rounding.  Between the two (and
//    when D has an edge shorter than 1 mm) the plain test over all edges runs.
//  - edges(a, b) lists, ascending, edges of D that include every edge whose
//    box (inflated by 1e-6 m) meets the box of a -> b (inflated likewise):
//    the only ones an exact intersection test can find crossing it.  D's
//    edges are grouped in runs of kBlock consecutive ones, each run boxed
//    (neighbours along D are neighbours in space), and the runs in groups
//    of kGroup, boxed; a query tests the boxes of the groups, then of the
//    runs of the groups it meets, then of the edges of those runs.  Tested in
//    ascending order, they give the crossings in the plain loop's order.
class WedgeIndex {
 public:
  // (`blocks`, `groups`: storage for the boxes, reused from call to call)
  WedgeIndex(const std::vector<Vec2>& D, const Vec2& c1, double r1, const Vec2& c2, double r2,
             double spacing, std::vector<Box2>& blocks, std::vector<Box2>& groups)
      : D_(D), blocks_(blocks), groups_(groups) {
    const double dist = (c2 - c1).norm();
    if (dist < spacing || dist + std::min(r1, r2) <= std::max(r1, r2)) {
      // the one circle of wedge_polygon
      single_ = true;
      c1_ = r1 >= r2 ? c1 : c2;
      r1_ = std::max(r1, r2);
      if (dist < spacing) { c1_ = 0.5 * (c1 + c2); r1_ = std::max(r1, r2) + 0.5 * dist; }
      rmin_ = r1_;
    } else {
      c1_ = c1; r1_ = r1; c2_ = c2; r2_ = r2;
      rmin_ = std::min(r1, r2);
      u_ = c2_ - c1_;
      L_ = u_.norm();
      uh_ = u_ / L_;
      k_ = (r2_ - r1_) / L_;
      root_ = std::sqrt(std::max(1e-300, 1 - k_ * k_));
      dr_ = r2_ - r1_;
    }
    const std::size_t N = D_.size();
    double lmax = 0, lmin = 1e300;
    for (const Vec2& p : D_) box_.expand(p);
    blocks_.assign((N + kBlock - 1) / kBlock, Box2{});
    for (std::size_t e = 0; e < N; ++e) {
      const Vec2& p = D_[e];
      const Vec2& q = D_[(e + 1) % N];
      const double l = (q - p).norm();
      lmax = std::max(lmax, l);
      lmin = std::min(lmin, l);
      Box2& bb = blocks_[e / kBlock];
      bb.expand(p);
      bb.expand(q);
    }
    groups_.assign((blocks_.size() + kGroup - 1) / kGroup, Box2{});
    for (std::size_t k = 0; k < blocks_.size(); ++k) {
      Box2& bb = blocks_[k];
      bb.inflate(2e-6);
      Box2& g = groups_[k / kGroup];
      g.expand(bb.lo);
      g.expand(bb.hi);
    }
    // sagitta of a chord of length L on a circle of radius r: <= L^2 / (4 r)
    sagitta_ = lmax * lmax / (4 * rmin_) + 1e-9;
    certified_ = lmin >= 1e-3 && rmin_ > 0;
    box_.inflate(1e-6);
  }

  bool inside(const Vec2& p) const {
    if (p.x() < box_.lo.x() || p.x() > box_.hi.x() || p.y() < box_.lo.y() || p.y() > box_.hi.y())
      return false;   // inside_convex needs p strictly inside D, so inside its box
    if (certified_) {
      const double f = shape_distance(p);
      if (f > 1e-6) return false;
      if (f < -(sagitta_ + 1e-6)) return true;
    }
    return inside_convex(D_, p);
  }

  // True when the segment a -> b is certainly outside D, by more than
  // 1e-6 m: f is 1-Lipschitz (a minimum of distances less radii), every
  // point of a -> b is within half its length of a or of b, so with f above
  // that half plus 1e-6 m at both ends the segment stays that far outside S,
  // which holds D: no edge test of D can find it crossing.
  bool misses(const Vec2& a, const Vec2& b) const {
    if (!certified_) return false;
    const double half = 0.5 * (b - a).norm() + 1e-6;
    return shape_distance(a) > half && shape_distance(b) > half;
  }

  // True when p is certainly inside D by more than 1e-6 m (inside()'s
  // second bound).  D is convex: a segment with both ends so is inside D by
  // as much all along, and no edge test of D can find it crossing.
  bool deep_inside(const Vec2& p) const {
    if (!certified_) return false;
    if (p.x() < box_.lo.x() || p.x() > box_.hi.x() || p.y() < box_.lo.y() || p.y() > box_.hi.y())
      return false;
    return shape_distance(p) < -(sagitta_ + 1e-6);
  }

  // the candidate edges for a -> b, ascending, into `out`
  void edges(const Vec2& a, const Vec2& b, std::vector<std::uint32_t>& out) const {
    out.clear();
    const std::size_t N = D_.size();
    const double x0 = std::min(a.x(), b.x()) - 1e-6, x1 = std::max(a.x(), b.x()) + 1e-6;
    const double y0 = std::min(a.y(), b.y()) - 1e-6, y1 = std::max(a.y(), b.y()) + 1e-6;
    if (x1 < box_.lo.x() || x0 > box_.hi.x() || y1 < box_.lo.y() || y0 > box_.hi.y()) return;
    auto misses = [&](const Box2& bb) {
      return x1 < bb.lo.x() || x0 > bb.hi.x() || y1 < bb.lo.y() || y0 > bb.hi.y();
    };
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      if (misses(groups_[g])) continue;
      const std::size_t k1 = std::min(blocks_.size(), (g + 1) * kGroup);
      for (std::size_t k = g * kGroup; k < k1; ++k) {
        if (misses(blocks_[k])) continue;
        const std::size_t e1 = std::min(N, (k + 1) * kBlock);
        for (std::size_t e = k * kBlock; e < e1; ++e) {
          const Vec2& p = D_[e];
          const Vec2& q = D_[e + 1 == N ? 0 : e + 1];
          if (std::max(p.x(), q.x()) + 2e-6 < x0 || std::min(p.x(), q.x()) - 2e-6 > x1 ||
              std::max(p.y(), q.y()) + 2e-6 < y0 || std::min(p.y(), q.y()) - 2e-6 > y1)
            continue;
          out.push_back(static_cast<std::uint32_t>(e));
        }
      }
    }
  }

 private:
  static constexpr std::size_t kBlock = 8, kGroup = 8;   // edges a run, runs a group

  // min over lambda in [0, 1] of |p - c(lambda)| - r(lambda) (convex in lambda)
  // (what does not depend on p, u_ to dr_, is computed once, by the
  // constructor, with the same operations: the same values)
  double shape_distance(const Vec2& p) const {
    if (single_) return (p - c1_).norm() - r1_;
    const Vec2 w = p - c1_;
    const double along = w.dot(uh_), h = std::abs(cross(uh_, w));
    double lam = (along + k_ * h / root_) / L_;
    lam = std::clamp(lam, 0.0, 1.0);
    return (w - lam * u_).norm() - (r1_ + lam * dr_);
  }

  const std::vector<Vec2>& D_;
  bool single_ = false, certified_ = false;
  Vec2 c1_{0, 0}, c2_{0, 0};
  double r1_ = 0, r2_ = 0, rmin_ = 0, sagitta_ = 0;
  // shape_distance's constants (two disks): u = c2 - c1, L = |u|, uh = u / L,
  // k = (r2 - r1) / L (|k| < 1: neither disk holds the other),
  // root = sqrt(max(1e-300, 1 - k^2)), dr = r2 - r1
  Vec2 u_{0, 0}, uh_{0, 0};
  double L_ = 1, k_ = 0, root_ = 1, dr_ = 0;
  Box2 box_;
  std::vector<Box2>& blocks_;   // the box of each run of kBlock edges, inflated by 2e-6 m
  std::vector<Box2>& groups_;   // the box of each kGroup runs' boxes
};

struct Crossing {
  std::size_t seg;   // window segment index (window[seg] -> window[seg+1])
  double t;          // along the ice segment
  double pos;        // position on D's boundary: edge index + fraction
  Vec2 point;
  bool entering;
};

void fill_wedge_polygon(std::vector<Vec2>& out, const Vec2& c1, double r1, const Vec2& c2,
                        double r2, double spacing) {
  out.clear();
  const double pi = std::numbers::pi;
  const double dist = (c2 - c1).norm();
  if (dist < spacing || dist + std::min(r1, r2) <= std::max(r1, r2)) {
    Vec2 c = r1 >= r2 ? c1 : c2;
    double r = std::max(r1, r2);
    if (dist < spacing) { c = 0.5 * (c1 + c2); r = std::max(r1, r2) + 0.5 * dist; }
    append_arc(out, c, r, 0.0, 2 * pi, spacing);
    return;
  }
  const Vec2 u = (c2 - c1) / dist;
  const double au = std::atan2(u.y(), u.x());
  const double g = std::acos(std::clamp((r1 - r2) / dist, -1.0, 1.0));
  auto on = [](const Vec2& c, double r, double a) {
    return Vec2(c.x() + r * std::cos(a), c.y() + r * std::sin(a));
  };
  append_arc(out, c2, r2, au - g, 2 * g, spacing);
  append_line(out, on(c2, r2, au + g), on(c1, r1, au + g), spacing);
  append_arc(out, c1, r1, au + g, 2 * pi - 2 * g, spacing);
  append_line(out, on(c1, r1, au - g), on(c2, r2, au - g), spacing);
}

}  // namespace

std::vector<Vec2> wedge_polygon(const Vec2& c1, double r1, const Vec2& c2, double r2,
                                double spacing) {
  std::vector<Vec2> out;
  fill_wedge_polygon(out, c1, r1, c2, r2, spacing);
  return out;
}

namespace {

using NodeId = IceEdge::NodeId;

/// A node of the edge's new sequence through the window: a kept node (id)
/// or a new point on the wedge's boundary (id = kNone).
struct SeqItem {
  NodeId id;
  Vec2 p;
};

/// remove_wedge's buffers, kept from break to break (one set per thread).
struct WedgeScratch {
  std::vector<Vec2> D, old_path, new_path, outline;
  std::vector<Box2> blocks, groups;
  std::vector<NodeId> cand, hits, back, fwd, win, kept, gone;
  std::vector<Vec2> run;
  std::vector<std::uint32_t> near_edges;
  std::vector<Crossing> xs;
  std::vector<SeqItem> seq;
  // set membership by node id: mark[id] == stamp (the hits, then the kept nodes)
  std::vector<std::uint32_t> mark;
  std::uint32_t stamp = 0;
  void mark_all(const std::vector<NodeId>& ids, std::size_t pool) {
    if (mark.size() < pool) mark.resize(pool, 0);
    if (++stamp == 0) {   // wrapped: start the stamps again
      std::fill(mark.begin(), mark.end(), 0);
      stamp = 1;
    }
    for (NodeId id : ids) mark[id] = stamp;
  }
  bool marked(NodeId id) const { return mark[id] == stamp; }
  // WedgeIndex::inside(position(id)) by node id, for one wedge: in_val[id]
  // when in_stamp[id] == in_gen (a node is the start of its segment and the
  // end of the one before: its test is done once)
  std::vector<std::uint32_t> in_stamp;
  std::vector<char> in_val;
  std::uint32_t in_gen = 0;
  void new_inside_memo(std::size_t pool) {
    if (in_stamp.size() < pool) {
      in_stamp.resize(pool, 0);
      in_val.resize(pool, 0);
    }
    if (++in_gen == 0) {   // wrapped: start the stamps again
      std::fill(in_stamp.begin(), in_stamp.end(), 0);
      in_gen = 1;
    }
  }
};

/// The edge segments that touch the wedge D (its box through the edge's
/// broadphase, then the exact test), marked in sc (for membership tests).
/// (The broadphase's order does not matter: only the set is used.)
void segments_in_wedge(const IceEdge& edge, const WedgeIndex& index, const std::vector<Vec2>& D,
                       const Box2& dbox, WedgeScratch& sc) {
  const std::size_t N = D.size();
  std::vector<std::uint32_t>& near_edges = sc.near_edges;
  std::vector<NodeId>& cand = sc.cand;
  edge.query_segments_unsorted(dbox, cand);
  sc.new_inside_memo(edge.pool_size());
  auto inside = [&](NodeId id) {   // index.inside(edge.position(id)), through sc's memo
    if (sc.in_stamp[id] == sc.in_gen) return sc.in_val[id] != 0;
    const bool v = index.inside(edge.position(id));
    sc.in_stamp[id] = sc.in_gen;
    sc.in_val[id] = v ? 1 : 0;
    return v;
  };
  auto seg_hits_D = [&](NodeId id) {
    const NodeId nx = edge.next(id);
    if (nx == IceEdge::kNone) return false;
    const Vec2 a = edge.position(id), b = edge.position(nx);
    if (inside(id) || inside(nx)) return true;
    if (index.misses(a, b)) return false;
    index.edges(a, b, near_edges);
    for (std::uint32_t e : near_edges) {
      const Vec2 p = D[e], q = D[(e + 1) % N];
      const double d1 = cross(q - p, a - p), d2 = cross(q - p, b - p);
      const double d3 = cross(b - a, p - a), d4 = cross(b - a, q - a);
      if ((d1 > 0) != (d2 > 0) && (d3 > 0) != (d4 > 0)) return true;
    }
    return false;
  };
  std::vector<NodeId>& hits = sc.hits;
  hits.clear();
  for (NodeId id : cand)
    if (seg_hits_D(id)) hits.push_back(id);
  sc.mark_all(hits, edge.pool_size());
}

/// The window: the nodes from start walked both ways until every hit
/// segment is inside it, and one node more each side (so that both ends lie
/// outside D).  A hit the walk could not reach counts a far conflict.
/// Into sc.win.
void wedge_window(const IceEdge& edge, NodeId start, const std::vector<NodeId>& hits,
                  std::size_t* far_conflicts, WedgeScratch& sc) {
  auto is_hit = [&](NodeId id) { return sc.marked(id); };
  std::vector<NodeId>& back = sc.back;  // nodes before start (nearest first)
  std::vector<NodeId>& fwd = sc.fwd;
  back.clear();
  fwd.clear();
  std::size_t found = is_hit(start) ? 1 : 0;
  NodeId b = start, f = start;
  for (std::size_t step = 0; step < kWalkLimit && found < hits.size(); ++step) {
    const NodeId pb = edge.prev(b), nf = edge.next(f);
    if (pb == IceEdge::kNone && nf == IceEdge::kNone) break;
    if (pb != IceEdge::kNone) { b = pb; back.push_back(b); if (is_hit(b)) ++found; }
    if (nf != IceEdge::kNone) { f = nf; fwd.push_back(f); if (is_hit(f)) ++found; }
  }
  if (found < hits.size() && far_conflicts) ++*far_conflicts;
  if (edge.prev(b) != IceEdge::kNone) back.push_back(edge.prev(b));
  if (edge.next(f) != IceEdge::kNone) fwd.push_back(edge.next(f));
  std::vector<NodeId>& win = sc.win;
  win.assign(back.rbegin(), back.rend());
  win.push_back(start);
  win.insert(win.end(), fwd.begin(), fwd.end());
}

/// The crossings of the window's hit segments with D's boundary, in edge
/// order, into sc.xs.
void boundary_crossings(const IceEdge& edge, const std::vector<NodeId>& win,
                        const WedgeIndex& index, const std::vector<Vec2>& D, WedgeScratch& sc) {
  const std::size_t N = D.size();
  std::vector<std::uint32_t>& near_edges = sc.near_edges;
  std::vector<Crossing>& xs = sc.xs;
  xs.clear();
  // index.deep_inside(position(win[deep_at])) == deep_val when deep_at is
  // set: a segment's end is the next one's start (its test is done once)
  std::size_t deep_at = win.size();
  bool deep_val = false;
  for (std::size_t i = 0; i + 1 < win.size(); ++i) {
    if (!sc.marked(win[i])) continue;   // (not a hit)
    const Vec2 a = edge.position(win[i]), bb = edge.position(win[i + 1]);
    if (deep_at == i ? deep_val : index.deep_inside(a)) {
      deep_val = index.deep_inside(bb);
      deep_at = i + 1;
      if (deep_val) continue;   // (both ends deep inside: no crossing)
    }
    const Vec2 d = bb - a;
    index.edges(a, bb, near_edges);
    for (std::uint32_t e : near_edges) {
      const Vec2 p = D[e], q = D[(e + 1) % N];
      const Vec2 ed = q - p;
      const double den = cross(d, ed);
      if (std::abs(den) < 1e-300) continue;
      const Vec2 w = p - a;
      const double t = cross(w, ed) / den, s = cross(w, d) / den;
      if (t < 0 || t >= 1 || s < 0 || s >= 1) continue;
      xs.push_back({i, t, static_cast<double>(e) + s, a + t * d, cross(ed, d) > 0});
    }
  }
  std::sort(xs.begin(), xs.end(), [](const Crossing& x, const Crossing& y) {
    return x.seg != y.seg ? x.seg < y.seg : x.t < y.t;
  });
}

/// std::fmod(x, n), for n > 0 integer-valued (D's vertex count): the same
/// value, without the library call for 0 <= x < 3n (new_sequence's
/// positions, in [n, 3n]).  There x - 2n (for x >= 2n) or x - n (for
/// x >= n) is exact (Sterbenz: y / 2 <= x <= 2y) and in [0, n): the exact
/// remainder x - floor(x / n) n, which is what fmod returns.
double mod_count(double x, double n) {
  if (!(x >= 0 && x < 3 * n)) return std::fmod(x, n);
  if (x >= 2 * n) return x - 2 * n;
  if (x >= n) return x - n;
  return x;
}

/// The new sequence through the window: kept nodes, and between each entry
/// into D and its exit D's boundary clockwise (the wedge's edge); with the
/// old and the new path between the first entry and the last exit.  False
/// when no entry has an exit (nothing to remove).
bool new_sequence(const IceEdge& edge, const std::vector<NodeId>& win, const std::vector<Crossing>& xs,
                  const std::vector<Vec2>& D, std::vector<SeqItem>& seq, std::vector<Vec2>& old_path,
                  std::vector<Vec2>& new_path) {
  const double spacing = edge.spacing();
  const std::size_t N = D.size();
  const double Nd = static_cast<double>(N);
  using Item = SeqItem;
  std::size_t next_node = 0;              // next window node to emit
  std::size_t cur = 0;
  bool any = false;
  while (cur < xs.size()) {
    const Crossing& c = xs[cur];
    if (!c.entering) { ++cur; continue; }  // inconsistent (touching): skip
    // exit: the next crossing clockwise along D among later exits
    std::size_t best = xs.size();
    double best_d = 1e300;
    for (std::size_t k = cur + 1; k < xs.size(); ++k) {
      if (xs[k].entering) continue;
      double dcw = mod_count(c.pos - xs[k].pos + 2.0 * Nd, Nd);
      if (dcw <= 0) dcw += Nd;
      if (dcw < best_d) { best_d = dcw; best = k; }
    }
    if (best == xs.size()) break;
    const Crossing& x = xs[best];
    for (; next_node <= c.seg; ++next_node) {
      const Vec2 p = edge.position(win[next_node]);
      seq.push_back({win[next_node], p});
      if (any) { old_path.push_back(p); new_path.push_back(p); }
    }
    any = true;
    // the old edge from c to x (what is removed)
    old_path.push_back(c.point);
    for (std::size_t k = c.seg + 1; k <= x.seg; ++k) old_path.push_back(edge.position(win[k]));
    old_path.push_back(x.point);
    // the new edge: c, D's vertices clockwise from c to x, x
    const std::size_t seq_c = seq.size();
    seq.push_back({IceEdge::kNone, c.point});
    long k = static_cast<long>(std::floor(c.pos));
    if (static_cast<double>(k) == c.pos) --k;
    const long Nl = static_cast<long>(N);
    for (std::size_t guard = 0; guard <= N; ++guard, --k) {
      const long km = ((k % Nl) + Nl) % Nl;
      double dk = mod_count(c.pos - static_cast<double>(km) + 2.0 * Nd, Nd);
      if (dk <= 0) dk += Nd;
      if (dk >= best_d) break;
      const Vec2& v = D[static_cast<std::size_t>(km)];
      if ((v - c.point).norm() < 0.5 * spacing || (v - x.point).norm() < 0.5 * spacing) continue;
      seq.push_back({IceEdge::kNone, v});
    }
    seq.push_back({IceEdge::kNone, x.point});
    for (std::size_t q = seq_c; q < seq.size(); ++q) new_path.push_back(seq[q].p);
    next_node = x.seg + 1;
    cur = best + 1;
    // an old node just before c, closer than spacing/2, is dropped
    if (seq_c >= 2 && seq[seq_c - 1].id != IceEdge::kNone && seq[seq_c - 1].id != win.front() &&
        (seq[seq_c - 1].p - c.point).norm() < 0.5 * spacing)
      seq.erase(seq.begin() + static_cast<long>(seq_c) - 1);
  }
  if (!any) return false;
  for (; next_node < win.size(); ++next_node) {
    Item it{win[next_node], edge.position(win[next_node])};
    // an old node just after an exit point, closer than spacing/2, is dropped
    if (!seq.empty() && seq.back().id == IceEdge::kNone && next_node + 1 < win.size() &&
        (it.p - seq.back().p).norm() < 0.5 * spacing)
      continue;
    seq.push_back(it);
  }

  return true;
}

/// The area between the old and the new path (the piece broken off), and its outline.
double piece_area(const std::vector<Vec2>& old_path, const std::vector<Vec2>& new_path,
                  std::vector<Vec2>& outline) {
  outline.assign(old_path.begin(), old_path.end());
  for (std::size_t i = new_path.size() - 1; i-- > 1;) outline.push_back(new_path[i]);
  double twice = 0;
  for (std::size_t i = 0; i < outline.size(); ++i)
    twice += cross(outline[i], outline[(i + 1) % outline.size()]);
  return 0.5 * std::abs(twice);
}


/// Applies the new sequence: erases the window nodes not kept, inserts the new points in order.
void apply_sequence(IceEdge& edge, const std::vector<NodeId>& win, const std::vector<SeqItem>& seq,
                    WedgeScratch& sc) {
  std::vector<NodeId>& kept = sc.kept;
  kept.clear();
  for (const SeqItem& it : seq)
    if (it.id != IceEdge::kNone) kept.push_back(it.id);
  sc.mark_all(kept, edge.pool_size());
  std::vector<NodeId>& gone = sc.gone;
  gone.clear();
  for (std::size_t i = 1; i + 1 < win.size(); ++i)
    if (!sc.marked(win[i])) gone.push_back(win[i]);
  edge.erase_nodes(gone);   // (erase() of each, in window order)
  // each run of new points after the node before it (insert_after of each)
  std::vector<Vec2>& run = sc.run;
  NodeId last = win.front();
  for (std::size_t i = 1; i < seq.size();) {
    if (seq[i].id != IceEdge::kNone) { last = seq[i++].id; continue; }
    run.clear();
    for (; i < seq.size() && seq[i].id == IceEdge::kNone; ++i) run.push_back(seq[i].p);
    last = edge.insert_run_after(last, run.data(), run.size());
  }
}

}  // namespace

double remove_wedge(IceEdge& edge, IceEdge::NodeId start, const Vec2& c1, double r1,
                    const Vec2& c2, double r2, std::vector<Vec2>* piece,
                    std::size_t* far_conflicts) {
  thread_local WedgeScratch sc;
  // the wedge as a polygon D, and its index
  fill_wedge_polygon(sc.D, c1, r1, c2, r2, edge.spacing());
  const std::vector<Vec2>& D = sc.D;
  Box2 dbox;
  for (const Vec2& p : D) dbox.expand(p);
  const WedgeIndex index(D, c1, r1, c2, r2, edge.spacing(), sc.blocks, sc.groups);
  // the edge segments it touches, and the window of the edge around them
  segments_in_wedge(edge, index, D, dbox, sc);
  const std::vector<NodeId>& hits = sc.hits;
  if (hits.empty()) return 0;
  wedge_window(edge, start, hits, far_conflicts, sc);
  const std::vector<NodeId>& win = sc.win;
  if (index.inside(edge.position(win.front())) || index.inside(edge.position(win.back())))
    return 0;  // the edge ends inside the wedge: leave it (cannot happen far from the ends)
  // where the window crosses D's boundary, and the edge that replaces it
  boundary_crossings(edge, win, index, D, sc);
  if (sc.xs.empty()) return 0;
  sc.seq.clear();
  sc.old_path.clear();
  sc.new_path.clear();
  if (!new_sequence(edge, win, sc.xs, D, sc.seq, sc.old_path, sc.new_path)) return 0;
  const double area = piece_area(sc.old_path, sc.new_path, piece ? *piece : sc.outline);
  apply_sequence(edge, win, sc.seq, sc);
  return area;
}

std::size_t clear_crushed_ice(IceEdge& edge, const Hull& hull, const ContactSet& contacts,
                              const Pose2& pose, const Twist2& nu, const Vec2& ice_velocity_E,
                              const CommitMemos& memos) {
  const Vec2 v_ice_B = pose.rotate_to_body(ice_velocity_E);
  const PoseFrame fr(pose);
  // Hull::contains and nearest_segment of node id at p_B, through its memos when there are
  auto contains = [&](IceEdge::NodeId id, const Vec2& p_B) {
    Hull::ContainsMemo* m = memos.contacts ? memos.contacts->contains_memo(id) : nullptr;
    return m ? hull.contains(p_B, *m) : hull.contains(p_B);
  };
  auto nearest = [&](IceEdge::NodeId id, const Vec2& p_B) {
    if (memos.loads && id < memos.loads->nodes.size())
      return hull.nearest_segment(p_B, memos.loads->nodes[id]);
    return hull.nearest_segment(p_B);
  };
  // (the buffer kept from call to call, one per thread: no allocation once warm)
  thread_local std::vector<IceEdge::NodeId> moved_ids;
  moved_ids.clear();
  for (const ContactZone& z : contacts.zones) {
    for (IceEdge::NodeId id : z.nodes) {
      if (!edge.alive(id)) continue;
      const Vec2 p_B = fr.to_body(edge.position(id));
      if (!contains(id, p_B)) continue;
      const std::size_t j = nearest(id, p_B);
      const HullSegment& s = hull.segment(j);
      if ((nu.point_velocity(p_B) - v_ice_B).dot(s.n) > 0) continue;  // still pressing
      Vec2 q = hull.closest_boundary_point(p_B) + kClearOffset * s.n;
      for (int k = 0; k < 4 && hull.contains(q); ++k) q += 10 * kClearOffset * s.n;
      edge.move(id, fr.to_earth(q));
      moved_ids.push_back(id);
    }
  }
  if (moved_ids.size() < 2) return moved_ids.size();
  // Cleared nodes lie on the waterline, each at the point nearest to where
  // it was: neighbours along the edge can land out of order along the hull
  // (a fold) or on top of each other.  Left in, folds make the edge run back
  // and forth along the hull, the overlap of a zone cancels itself out and
  // refine() fills the folds with ever more nodes: in ice too thick to
  // break the hull then slides through the sheet without force.  So a
  // cleared node whose neighbours were cleared too is dropped when it is
  // not between them along the waterline, or lies within spacing / 4 of the
  // previous one (MODEL.md section 12, decision 7).
  std::sort(moved_ids.begin(), moved_ids.end());
  auto was_moved = [&](IceEdge::NodeId id) {
    return id != IceEdge::kNone && std::binary_search(moved_ids.begin(), moved_ids.end(), id);
  };
  const double perimeter = hull.perimeter();
  auto arc = [&](IceEdge::NodeId id) {
    const Vec2 p_B = fr.to_body(edge.position(id));
    const std::size_t j = nearest(id, p_B);
    const HullSegment& sg = hull.segment(j);
    return hull.arc_start(j) + std::clamp((p_B - sg.a).dot(sg.t), 0.0, sg.length);
  };
  auto ahead = [&](double from, double to) {   // signed arc length from -> to, in (-P/2, P/2]
    double d = std::fmod(to - from, perimeter);
    if (d > perimeter / 2) d -= perimeter;
    if (d <= -perimeter / 2) d += perimeter;
    return d;
  };
  const double close = 0.25 * edge.spacing();
  std::size_t dropped = 0;
  for (IceEdge::NodeId id : moved_ids) {
    if (!edge.alive(id)) continue;
    const IceEdge::NodeId a = edge.prev(id), b = edge.next(id);
    if (!was_moved(a) || !was_moved(b) || !edge.alive(a) || !edge.alive(b)) continue;
    const double sa = arc(a), si = arc(id), sb = arc(b);
    const double d1 = ahead(sa, si), d2 = ahead(si, sb);
    const bool fold = (d1 > 0) != (d2 > 0) || d1 == 0 || d2 == 0;
    if (fold || (edge.position(id) - edge.position(a)).norm() < close) {
      edge.erase(id);
      ++dropped;
    }
  }
  (void)dropped;
  return moved_ids.size();
}

CommitStats commit_step(IceEdge& edge, const Hull& hull,
                        const ContactSet& contacts, const IceLoads& loads, const Pose2& pose,
                        const Twist2& nu, double time, std::vector<BreakEvent>* events,
                        const Vec2& ice_velocity_E, const CommitMemos& memos) {
  CommitStats st;
  for (std::size_t k = 0; k < contacts.zones.size(); ++k) {
    const ZoneLoad& zl = loads.zones[k];
    if (!zl.breaks()) continue;
    const ContactZone& z = contacts.zones[k];
    // a live node of the zone to start from (a previous wedge may have taken it)
    IceEdge::NodeId start = IceEdge::kNone;
    for (IceEdge::NodeId id : z.nodes)
      if (edge.alive(id) && (edge.position(id) - zl.first_E).norm() <= zl.radius_first * 0.999 + 1e-12) {
        start = id;
        break;
      }
    if (start == IceEdge::kNone) continue;
    BreakEvent ev;
    ev.area = remove_wedge(edge, start, zl.first_E, zl.radius_first, zl.last_E, zl.radius_last,
                           events ? &ev.piece_E : nullptr, &st.far_conflicts);
    if (ev.area <= 0) continue;
    ev.time = time;
    ev.centre_E = 0.5 * (zl.first_E + zl.last_E);
    ev.radius_first = zl.radius_first;
    ev.radius_last = zl.radius_last;
    ev.opening_angle = zl.opening_angle;
    ev.vertical_force = zl.vertical;
    ev.failure_load = zl.failure_load;
    ev.zone_nodes = z.nodes.size();
    ++st.breaks;
    st.area_removed += ev.area;
    if (events) events->push_back(std::move(ev));
  }
  st.cleared_nodes = clear_crushed_ice(edge, hull, contacts, pose, nu, ice_velocity_E, memos);
  edge.release_freed();
  return st;
}

}  // namespace levelice
