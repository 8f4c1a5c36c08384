// The hull waterline (MODEL.md §3): a closed, simple, counter-clockwise
// polygon of nodes in the body frame B, each node carrying the hull slope
// angle phi (angle between the hull surface and the horizontal plane,
// measured in the vertical plane normal to the waterline; (0, 90] deg).
//
// A Hull is immutable once made: make() validates and precomputes each
// segment's length, unit tangent t (counter-clockwise), outward unit normal
// n = (t.y, -t.x), slope (mean of its end nodes) and the unit bisectors at
// the nodes that split the polygon's inside into nearest-segment regions
// (used to treat a sharp stem symmetrically, MODEL.md §10.5).
//
// Point queries (contains, nearest_segment) are the inner loop of contact
// detection and force evaluation.  make() also builds a uniform grid over
// the hull's box (plus a margin): each cell lists the segments that can be
// nearest to some point of the cell, and says whether the whole cell is
// surely inside, surely outside or near the waterline.  The grid only
// narrows the search: every answer is the one the plain scan over all
// segments gives (the same index on ties, the same distance, bit for bit).
#pragma once

#include "levelice/ice/geometry.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace levelice {

struct HullSegment {
  Vec2 a, b;          ///< end points in B, m
  Vec2 t;             ///< unit tangent a -> b
  Vec2 n;             ///< outward unit normal (into the water/ice)
  double length;      ///< m
  double slope;       ///< phi, rad
  double sin_phi, cos_phi, tan_phi;
};

class Hull {
 public:
  /// The most nodes a waterline may have: a ship's needs a few hundred, and
  /// the self-intersection check is quadratic in the count (issue 17 case 8:
  /// 200 000 nodes took minutes and gigabytes).
  static constexpr std::size_t kMaxNodes = 10000;

  /// Validates and builds the hull.  `points` must close (last == first
  /// within 1e-9 m; the duplicate is dropped), have at least 3 and at most
  /// kMaxNodes distinct nodes, run counter-clockwise, not self-intersect, and `slopes_rad`
  /// (one per point, the closing duplicate included) must lie in (0, pi/2].
  /// Throws InputError(where, key, ...) naming `key` (e.g. "hull.waterline").
  static Hull make(const std::vector<Vec2>& points, const std::vector<double>& slopes_rad,
                   const std::string& where, const std::string& key = "hull.waterline");

  std::size_t size() const { return nodes_.size(); }
  const Vec2& node(std::size_t i) const { return nodes_[i]; }
  double node_slope(std::size_t i) const { return slopes_[i]; }
  const HullSegment& segment(std::size_t j) const { return segments_[j]; }
  const std::vector<HullSegment>& segments() const { return segments_; }
  /// inward unit bisector at node i (between segment i-1 and segment i)
  const Vec2& bisector(std::size_t i) const { return bisectors_[i]; }

  /// Strictly inside.  A point within 1e-9 m of the boundary is outside: it
  /// touches the hull but does not penetrate it (zero depth, zero area).
  bool contains(const Vec2& p_B) const;
  /// A remembered answer of contains (see the overload below).
  struct ContainsMemo {
    Vec2 p{0, 0};              ///< the point last tested near the waterline
    double radius = -1;        ///< the answer holds within this distance of p
    std::uint64_t hull = 0;    ///< the hull's uid (0: empty memo)
    bool inside = false;       ///< the answer at p
  };
  /// contains(p_B), the same answer, through a memo of an earlier test near
  /// the waterline (where contains() is dear): a point farther than D from
  /// the waterline keeps its side, and its distance stays above 1e-9 m,
  /// while it moves by less than D - 1e-9 m (less an allowance for
  /// rounding).  Tests away from the waterline, which the box or the grid
  /// answer at once, are remembered too, for a smaller D: how far the point
  /// lies beyond a side of the box, or the grid cell's lower bound of the
  /// distance to the waterline.
  /// (The memo's test is inline; past it, contains_search out of line.)
  bool contains(const Vec2& p_B, ContainsMemo& memo) const {
    double slack;
    return contains(p_B, memo, slack);
  }
  /// The same, and in `slack` how much farther p_B can move and keep the
  /// answer by the memo (its radius less the distance from its point).
  bool contains(const Vec2& p_B, ContainsMemo& memo, double& slack) const {
    if (memo.hull == uid_) {
      const double from = (p_B - memo.p).norm();
      if (from < memo.radius) { slack = memo.radius - from; return memo.inside; }
    }
    const bool in = contains_search(p_B, memo);
    slack = memo.radius;   // (the search remembers p_B itself)
    return in;
  }
  /// Index of the segment nearest to p_B and the distance to it (m).
  std::size_t nearest_segment(const Vec2& p_B, double* distance = nullptr) const;
  /// A remembered answer of nearest_segment (see the overload below).
  struct NearestMemo {
    Vec2 p{0, 0};              ///< the point last searched
    long cell = -2;            ///< its grid cell (-1: outside the grid; for tests)
    double radius = -1;        ///< the answer holds within this distance of p, in the cell
    std::uint64_t hull = 0;    ///< the hull's uid (0: empty memo)
    std::uint32_t j = 0;       ///< the answer at p
  };
  /// nearest_segment(p_B), the same answer, through a memo of an earlier
  /// query (cheap when p_B is near the remembered point: a point that moves
  /// a little between evaluations).  The answer is the argmin over all
  /// segments, whose distances change by at most |p_B - p| when the point
  /// moves (1-Lipschitz): with the gap g between the nearest and the second
  /// nearest segment at p, the answer stays within g / 2 (less an allowance
  /// for rounding), in any cell.  The second nearest is bounded below by the
  /// cell's candidates and, for the segments left out of its list, by the
  /// grid's bound of their distance.  Otherwise searched, and the memo
  /// remembers p_B.
  /// (The memo's hit is tested inline; a miss searches out of line.)
  std::size_t nearest_segment(const Vec2& p_B, NearestMemo& memo) const {
    if (memo.hull == uid_ && (p_B - memo.p).norm() < memo.radius) return memo.j;
    return nearest_segment_search(p_B, memo);
  }
  /// Nearest point on the boundary.
  Vec2 closest_boundary_point(const Vec2& p_B) const;
  /// True when segment j supports the hull: the whole waterline lies on the
  /// inner side of its line (every segment of a convex waterline does).
  /// contains() answers a point beyond such a line at once.
  bool supports(std::size_t j) const { return support_eta_[j] >= 0; }
  /// True when p_B is surely outside the hull and farther than `m` (m) from
  /// the waterline, by the grid alone (cheap; false when in doubt).
  bool outside_by_more_than(const Vec2& p_B, double m) const {
    const long c = grid_.cell(p_B);
    if (c < 0) return false;
    const std::size_t k = static_cast<std::size_t>(c);
    return grid_.side[k] == 2 && static_cast<double>(grid_.dlo[k]) > m;
  }
  /// Largest t in [0, 1] at which p_B + t (q_B - p_B) meets the waterline
  /// (a segment's end points included), or -1 if it does not.
  double last_crossing(const Vec2& p_B, const Vec2& q_B) const;
  /// The plain scans over every segment that the grid narrows: same answers
  /// as contains() and nearest_segment() (kept for tests and as the reference).
  bool contains_scan(const Vec2& p_B) const;
  std::size_t nearest_scan(const Vec2& p_B, double* distance = nullptr) const;

  /// One per hull geometry, made by make() (a copy keeps it).
  std::uint64_t uid() const { return uid_; }
  const Box2& bounds() const { return bounds_; }   ///< in B
  double x_min() const { return bounds_.lo.x(); }
  double x_max() const { return bounds_.hi.x(); }
  double max_beam() const { return bounds_.hi.y() - bounds_.lo.y(); }
  double area() const { return area_; }            ///< waterplane area, m^2
  /// radius of the circle about B's origin that holds the hull, m
  double radius() const { return radius_; }
  /// length of the waterline, m, and the arc length at which segment j starts
  /// (counter-clockwise from node 0)
  double perimeter() const { return perimeter_; }
  double arc_start(std::size_t j) const { return arc_start_[j]; }

 private:
  // contains(p_B, memo) past the memo's test: tests, remembers p_B near the
  // waterline
  bool contains_search(const Vec2& p_B, ContainsMemo& memo) const;
  // nearest_segment(p_B, memo) past the memo's test: searches, remembers p_B
  std::size_t nearest_segment_search(const Vec2& p_B, NearestMemo& memo) const;

  std::vector<Vec2> nodes_;
  std::vector<double> slopes_;
  std::vector<HullSegment> segments_;
  std::vector<Vec2> bisectors_;
  std::vector<double> arc_start_;
  double perimeter_ = 0;
  // y-bands of the bounding box, each listing the segments that overlap it:
  // a point's inside test needs only the segments of its band
  std::vector<std::vector<std::uint32_t>> bands_;
  double band_y0_ = 0, band_h_ = 1;
  /// the crossing-number parity of p over its band's segments (odd: inside,
  /// unless p is on the waterline)
  bool band_parity(const Vec2& p) const;
  // the query grid (see the file comment): cell (i, k) covers
  // [x0 + i h, x0 + (i+1) h) x [y0 + k h, y0 + (k+1) h)
  struct Grid {
    double x0 = 0, y0 = 0, h = 1;
    long nx = 0, ny = 0;
    std::vector<std::uint32_t> start;   // per cell: its candidates are list[start[c] .. start[c+1])
    std::vector<std::uint32_t> list;    // segment indices, ascending per cell
    std::vector<std::uint8_t> side;     // per cell: 0 near the waterline, 1 surely inside, 2 surely outside
    std::vector<std::uint32_t> tstart, tlist;  // per cell: the segments touching it
    std::vector<float> dlo;             // per cell: a lower bound of the distance to the waterline
    std::vector<float> dfar;            // per cell: a lower bound of the distance to the segments not in its list
    std::vector<std::uint32_t> support; // per cell near the waterline: a supporting segment (kNoSupport: none)
    long cell(const Vec2& p) const {    // -1 outside the grid
      const double fx = (p.x() - x0) / h, fy = (p.y() - y0) / h;
      if (!(fx >= 0 && fy >= 0 && fx < static_cast<double>(nx) && fy < static_cast<double>(ny))) return -1;
      return static_cast<long>(fy) * nx + static_cast<long>(fx);
    }
  };
  Grid grid_;
  void build_grid();
  // Supporting lines: segment j supports the hull when the whole waterline
  // lies on its inner side, (x - a_j) . n_j <= support_eta_[j] for every
  // node x (eta_j >= 0, within rounding of 0; kNoSupport in the grid where
  // no segment of a cell's list does).  A point with (p - a_j) . n_j - eta_j
  // beyond the tolerance is then outside the hull, farther than that from
  // it: contains() answers false at once (the same answer as the crossing
  // parity's).
  static constexpr std::uint32_t kNoSupport = 0xffffffffu;
  std::vector<double> support_eta_;
  // the certificate: true when p lies beyond cell k's supporting line by
  // more than `beyond` (its distance past the line, less eta, in `e`)
  // the allowance for the rounding of distances at p (far less than 1e-9 m
  // per metre of coordinates)
  double rounding_slack(const Vec2& p) const {
    return 1e-9 * (1.0 + radius_ + std::abs(p.x()) + std::abs(p.y()));
  }
  bool beyond_support(const Vec2& p, std::size_t k, double beyond, double& e) const {
    const std::uint32_t j = grid_.support[k];
    if (j == kNoSupport) return false;
    const HullSegment& sg = segments_[j];
    e = (p - sg.a).dot(sg.n) - support_eta_[j];
    return e > beyond;
  }
  Box2 bounds_;
  double area_ = 0, radius_ = 0;
  std::uint64_t uid_ = 0;   // made by make(): one per hull geometry (a copy keeps it)
};

}  // namespace levelice
